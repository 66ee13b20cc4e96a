//! The bench calibration CSV (the paper's PWM-to-thrust bench, Section III).
//!
//! `#` lines are comments; the header is `throttle_pct,thrust_n` (or
//! `throttle_pct,thrust_g` for a scale that reads grams), then one row per
//! bench point with throttle strictly increasing within 0..=100 % and thrust
//! not negative. Between points the thrust is interpolated linearly (below the
//! first point, linearly to 0 N at 0 %; above the last, held).

use crate::formats::text::{comment_block, header, lines, num, number, short, MAX_ROWS};
use crate::formats::FormatError;

// ------------------------------------------------------------ calibration

/// A bench table: throttle against measured thrust.
#[derive(Clone, Debug, PartialEq)]
pub struct Calibration {
    /// (throttle %, thrust N), throttle strictly increasing.
    pub points: Vec<(f64, f64)>,
}

impl Calibration {
    /// Parses a bench CSV (see the module docs); errors name the line and column.
    pub fn from_csv(text: &str, source: &str) -> Result<Self, FormatError> {
        let mut rows = lines(text);
        let (hl, header_text, cols) = header(&mut rows, source, "`throttle_pct,thrust_n`")?;
        let grams = match cols.as_slice() {
            ["throttle_pct", "thrust_n"] => false,
            ["throttle_pct", "thrust_g"] => true,
            _ => {
                return Err(FormatError::line(
                    source,
                    hl,
                    format!(
                    "header must be `throttle_pct,thrust_n` or `throttle_pct,thrust_g`, got `{}`",
                    short(header_text)
                ),
                ))
            }
        };
        let thrust_col = if grams { "thrust_g" } else { "thrust_n" };
        let mut points: Vec<(f64, f64)> = Vec::new();
        for (ln, l) in rows {
            let cells: Vec<&str> = l.split(',').collect();
            if cells.len() != 2 {
                return Err(FormatError::line(
                    source,
                    ln,
                    format!("expected 2 columns, got {}", cells.len()),
                ));
            }
            let throttle = number(source, ln, "throttle_pct", cells[0])?;
            let thrust = number(source, ln, thrust_col, cells[1])?;
            if !(0.0..=100.0).contains(&throttle) {
                return Err(FormatError::cell(
                    source,
                    ln,
                    "throttle_pct",
                    format!("must be within 0..=100, got {throttle}"),
                ));
            }
            if let Some((prev, _)) = points.last() {
                if throttle <= *prev {
                    return Err(FormatError::cell(
                        source,
                        ln,
                        "throttle_pct",
                        format!("must increase, {throttle} after {prev}"),
                    ));
                }
            }
            if thrust < 0.0 {
                return Err(FormatError::cell(
                    source,
                    ln,
                    thrust_col,
                    format!("must not be negative, got {thrust}"),
                ));
            }
            if points.len() >= MAX_ROWS {
                return Err(FormatError::line(
                    source,
                    ln,
                    format!("more than {MAX_ROWS} rows"),
                ));
            }
            points.push((throttle, if grams { thrust * 9.80665e-3 } else { thrust }));
        }
        if points.is_empty() {
            return Err(FormatError::line(
                source,
                hl,
                "no bench points after the header",
            ));
        }
        Ok(Self { points })
    }

    /// The CSV form (thrust in N), read back equal by [`Self::from_csv`].
    pub fn to_csv(&self, comment: &str) -> String {
        let mut s = comment_block(comment);
        s.push_str("throttle_pct,thrust_n\n");
        for (t, f) in &self.points {
            s.push_str(&format!("{},{}\n", num(*t), num(*f)));
        }
        s
    }

    /// Thrust at `throttle_pct`, N (linear between points, to 0 N at 0 %, held above).
    pub fn thrust_n(&self, throttle_pct: f64) -> f64 {
        let p = &self.points;
        let t = if throttle_pct.is_finite() {
            throttle_pct.clamp(0.0, 100.0)
        } else {
            0.0
        };
        let (t0, f0) = p[0];
        if t <= t0 {
            return if t0 > 0.0 { f0 * t / t0 } else { f0 };
        }
        for w in p.windows(2) {
            let ((a, fa), (b, fb)) = (w[0], w[1]);
            if t <= b {
                return fa + (fb - fa) * (t - a) / (b - a);
            }
        }
        p[p.len() - 1].1
    }

    /// The throttle that gives `thrust_n` by the same interpolation (the
    /// table's thrust must rise; where it is flat the lowest throttle is taken).
    pub fn throttle_pct(&self, thrust_n: f64) -> f64 {
        let p = &self.points;
        let (t0, f0) = p[0];
        if thrust_n <= f0 {
            return if f0 > 0.0 {
                t0 * thrust_n.max(0.0) / f0
            } else {
                t0
            };
        }
        for w in p.windows(2) {
            let ((a, fa), (b, fb)) = (w[0], w[1]);
            if thrust_n <= fb && fb > fa {
                return a + (b - a) * (thrust_n - fa) / (fb - fa);
            }
        }
        p[p.len() - 1].0
    }
}

//! The flight-log CSV: `#` comments, a header, then rows. Columns: `t_s`
//! (strictly increasing, s); per motor i = 1..N one of `rpm_i`,
//! `throttle_i_pct` (0..100) or `pwm_i_us` (1000..2000 us, taken as
//! `throttle = (pwm - 1000) / 10` %), all motors the same kind; optional
//! measured `roll_rad`, `pitch_rad`, `yaw_rad` (Z-Y-X Euler angles, as in the
//! simulator). Throttle and PWM need a calibration. Each row's command is
//! held until the next row (zero-order hold, as the logger sampled it).

use crate::formats::text::{comment_block, header, lines, num, number, short, MAX_ROWS};
use crate::formats::FormatError;

/// PWM pulse width to throttle: 1000 us is 0 %, 2000 us is 100 %.
pub fn throttle_from_pwm_us(pwm_us: f64) -> f64 {
    ((pwm_us - 1000.0) / 10.0).clamp(0.0, 100.0)
}

/// Throttle to PWM pulse width, the inverse of [`throttle_from_pwm_us`].
pub fn pwm_us_from_throttle(throttle_pct: f64) -> f64 {
    1000.0 + 10.0 * throttle_pct
}

// ------------------------------------------------------------ flight log

/// What a log's motor columns hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CommandKind {
    Rpm,
    ThrottlePct,
    PwmUs,
}

impl CommandKind {
    fn column(self, i: usize) -> String {
        match self {
            Self::Rpm => format!("rpm_{i}"),
            Self::ThrottlePct => format!("throttle_{i}_pct"),
            Self::PwmUs => format!("pwm_{i}_us"),
        }
    }
}

/// One logged instant.
#[derive(Clone, Debug, PartialEq)]
pub struct LogRow {
    pub t_s: f64,
    /// One command per motor, in the log's unit.
    pub commands: Vec<f64>,
    /// Measured roll, pitch, yaw where logged, rad.
    pub measured_rad: [Option<f64>; 3],
}

/// A parsed flight log.
#[derive(Clone, Debug, PartialEq)]
pub struct FlightLog {
    pub kind: CommandKind,
    pub motors: usize,
    /// Which of roll, pitch, yaw the log measured.
    pub has_measured: [bool; 3],
    pub rows: Vec<LogRow>,
}

const ANGLE_COLUMNS: [&str; 3] = ["roll_rad", "pitch_rad", "yaw_rad"];

impl FlightLog {
    /// Parses a flight-log CSV (see the module docs); errors name the line and column.
    pub fn from_csv(text: &str, source: &str) -> Result<Self, FormatError> {
        let mut rows = lines(text);
        let (hl, _, cols) = header(&mut rows, source, "starting `t_s,`")?;
        if cols.first() != Some(&"t_s") {
            return Err(FormatError::line(
                source,
                hl,
                format!("the first column must be `t_s`, got `{}`", short(cols[0])),
            ));
        }
        for (k, c) in cols.iter().enumerate() {
            if cols[..k].contains(c) {
                return Err(FormatError::line(
                    source,
                    hl,
                    format!("column `{}` appears twice", short(c)),
                ));
            }
        }
        let kind = [
            CommandKind::Rpm,
            CommandKind::ThrottlePct,
            CommandKind::PwmUs,
        ]
        .into_iter()
        .find(|k| cols.contains(&k.column(1).as_str()))
        .ok_or_else(|| {
            FormatError::line(
                source,
                hl,
                "no motor columns: expected `rpm_1`, `throttle_1_pct` or `pwm_1_us` and on",
            )
        })?;
        let mut motor_idx = Vec::new();
        while let Some(pos) = cols
            .iter()
            .position(|c| *c == kind.column(motor_idx.len() + 1))
        {
            motor_idx.push(pos);
            if motor_idx.len() > crate::physics::vehicle::MAX_MOTORS {
                return Err(FormatError::line(
                    source,
                    hl,
                    format!("more than {} motors", crate::physics::vehicle::MAX_MOTORS),
                ));
            }
        }
        let angle_idx: [Option<usize>; 3] =
            ANGLE_COLUMNS.map(|a| cols.iter().position(|c| *c == a));
        for (k, c) in cols.iter().enumerate().skip(1) {
            if !motor_idx.contains(&k) && !angle_idx.contains(&Some(k)) {
                return Err(FormatError::line(
                    source,
                    hl,
                    format!(
                        "unknown column `{}` (motor columns run {}..{} without gaps, one kind; angles are {})",
                        short(c),
                        kind.column(1),
                        kind.column(motor_idx.len()),
                        ANGLE_COLUMNS.join(", ")
                    ),
                ));
            }
        }
        let mut out = Vec::new();
        for (ln, l) in rows {
            let cells: Vec<&str> = l.split(',').collect();
            if cells.len() != cols.len() {
                return Err(FormatError::line(
                    source,
                    ln,
                    format!("expected {} columns, got {}", cols.len(), cells.len()),
                ));
            }
            let t_s = number(source, ln, "t_s", cells[0])?;
            if t_s < 0.0 {
                return Err(FormatError::cell(
                    source,
                    ln,
                    "t_s",
                    format!("must not be negative, got {t_s}"),
                ));
            }
            if let Some(prev) = out.last().map(|r: &LogRow| r.t_s) {
                if t_s <= prev {
                    return Err(FormatError::cell(
                        source,
                        ln,
                        "t_s",
                        format!("must increase, {t_s} after {prev}"),
                    ));
                }
            }
            if t_s > 1.0e5 {
                return Err(FormatError::cell(
                    source,
                    ln,
                    "t_s",
                    format!("at most 1e5 s, got {t_s}"),
                ));
            }
            let mut commands = Vec::with_capacity(motor_idx.len());
            for (i, &c) in motor_idx.iter().enumerate() {
                let name = kind.column(i + 1);
                let v = number(source, ln, &name, cells[c])?;
                let (lo, hi) = match kind {
                    CommandKind::Rpm => (0.0, 1.0e6),
                    CommandKind::ThrottlePct => (0.0, 100.0),
                    CommandKind::PwmUs => (0.0, 3000.0),
                };
                if !(lo..=hi).contains(&v) {
                    return Err(FormatError::cell(
                        source,
                        ln,
                        &name,
                        format!("must be within {lo}..={hi}, got {v}"),
                    ));
                }
                commands.push(v);
            }
            let mut measured_rad = [None; 3];
            for k in 0..3 {
                if let Some(c) = angle_idx[k] {
                    let v = number(source, ln, ANGLE_COLUMNS[k], cells[c])?;
                    if v.abs() > 100.0 {
                        return Err(FormatError::cell(
                            source,
                            ln,
                            ANGLE_COLUMNS[k],
                            format!("an angle in rad within +-100, got {v}"),
                        ));
                    }
                    measured_rad[k] = Some(v);
                }
            }
            if out.len() >= MAX_ROWS {
                return Err(FormatError::line(
                    source,
                    ln,
                    format!("more than {MAX_ROWS} rows"),
                ));
            }
            out.push(LogRow {
                t_s,
                commands,
                measured_rad,
            });
        }
        if out.len() < 2 {
            return Err(FormatError::line(
                source,
                hl,
                "a log needs at least two rows after the header",
            ));
        }
        Ok(Self {
            kind,
            motors: motor_idx.len(),
            has_measured: angle_idx.map(|i| i.is_some()),
            rows: out,
        })
    }

    /// The CSV form, read back equal by [`Self::from_csv`].
    pub fn to_csv(&self, comment: &str) -> String {
        let mut s = comment_block(comment);
        let mut header = vec!["t_s".to_owned()];
        header.extend((1..=self.motors).map(|i| self.kind.column(i)));
        for k in 0..3 {
            if self.has_measured[k] {
                header.push(ANGLE_COLUMNS[k].to_owned());
            }
        }
        s.push_str(&header.join(","));
        s.push('\n');
        for r in &self.rows {
            let mut cells = vec![num(r.t_s)];
            cells.extend(r.commands.iter().map(|c| num(*c)));
            for k in 0..3 {
                if self.has_measured[k] {
                    cells.push(num(r.measured_rad[k].unwrap_or(0.0)));
                }
            }
            s.push_str(&cells.join(","));
            s.push('\n');
        }
        s
    }
}

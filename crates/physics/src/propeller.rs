//! Propeller coefficients: tabulated (rpm, J) -> (CT, CP) data or constants.
//!
//! Interpolation follows MODEL.md: linear in J within each tabulated rpm, then
//! linear in rpm between the two neighbouring tabulated rpms. Outside the
//! table the edge is held: J below the first row takes the first row's values
//! and is flagged (`below_data`), J above the last row takes the last row,
//! rpm outside the tabulated range takes the nearest tabulated rpm.

use std::sync::Arc;

use crate::error::ModelError;

/// Thrust and power coefficients at one operating point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coefficients {
    /// CT = T / (rho n^2 D^4).
    pub ct: f64,
    /// CP = P / (rho n^3 D^5).
    pub cp: f64,
    /// True when J was below the first tabulated row (descent into the own wake).
    pub below_data: bool,
}

/// One tabulated rpm: rows of (J, CT, CP), J strictly increasing.
#[derive(Clone, Debug, PartialEq)]
pub struct RpmBlock {
    pub rpm: f64,
    pub j: Vec<f64>,
    pub ct: Vec<f64>,
    pub cp: Vec<f64>,
    /// First J and 1 / (mean J step), a start guess for the row search.
    j0: f64,
    inv_step: f64,
}

impl RpmBlock {
    /// Builds a block, checking that J strictly increases and all values are finite.
    pub fn new(rpm: f64, rows: Vec<(f64, f64, f64)>, source: &str) -> Result<Self, ModelError> {
        let bad = |message: String| ModelError::PropellerData {
            source_name: source.to_owned(),
            line: 0,
            message,
        };
        if rows.is_empty() {
            return Err(bad(format!("rpm {rpm}: block has no rows")));
        }
        if !(rpm.is_finite() && rpm > 0.0) {
            return Err(bad(format!("rpm must be a positive number, got {rpm}")));
        }
        let mut j = Vec::with_capacity(rows.len());
        let mut ct = Vec::with_capacity(rows.len());
        let mut cp = Vec::with_capacity(rows.len());
        for (k, &(jk, ctk, cpk)) in rows.iter().enumerate() {
            if !(jk.is_finite() && ctk.is_finite() && cpk.is_finite()) {
                return Err(bad(format!(
                    "rpm {rpm}, row {}: non-finite J, CT or CP",
                    k + 1
                )));
            }
            if let Some(&prev) = j.last() {
                if jk <= prev {
                    return Err(bad(format!(
                        "rpm {rpm}: J must strictly increase, got {jk} after {prev}"
                    )));
                }
            }
            j.push(jk);
            ct.push(ctk);
            cp.push(cpk);
        }
        let j0 = j[0];
        let span = j[j.len() - 1] - j0;
        let inv_step = if j.len() > 1 {
            (j.len() - 1) as f64 / span
        } else {
            0.0
        };
        Ok(Self {
            rpm,
            j,
            ct,
            cp,
            j0,
            inv_step,
        })
    }

    /// (CT, CP, below_data) at advance ratio `j`, linear between rows, edges held.
    #[inline(always)]
    fn at(&self, j: f64) -> (f64, f64, bool) {
        let n = self.j.len();
        if j <= self.j0 || n == 1 {
            return (self.ct[0], self.cp[0], j < self.j0);
        }
        if j >= self.j[n - 1] {
            return (self.ct[n - 1], self.cp[n - 1], false);
        }
        // Start from the uniform-grid guess, then walk to the bracketing row.
        let mut i = (((j - self.j0) * self.inv_step) as usize).min(n - 2);
        while i > 0 && self.j[i] > j {
            i -= 1;
        }
        while i + 2 < n && self.j[i + 1] <= j {
            i += 1;
        }
        let w = (j - self.j[i]) / (self.j[i + 1] - self.j[i]);
        (
            self.ct[i] + w * (self.ct[i + 1] - self.ct[i]),
            self.cp[i] + w * (self.cp[i + 1] - self.cp[i]),
            false,
        )
    }
}

/// The table around one operating point, linear in J: within
/// `j_lo <= J <= j_hi` the bilinear interpolation at the held rpm equals
/// `ct0 + ct1 x` and `cp0 + cp1 x` exactly (up to rounding), with
/// `x = clamp(J, j_floor, j_ceil)`, because both tabulated rpms are linear in
/// J between the same pair of their rows. The clamp is the held edge: the
/// piece of a block's first row reaches down to J = -infinity with
/// `j_floor` its first J (below it the first row's values hold), the last
/// row's piece up to +infinity with `j_ceil` its last J. So a hover, where J
/// crosses 0 (the first tabulated J) from one RK4 stage to the next, stays
/// on one piece. A step's RK4 stages move J very little, so they mostly stay
/// inside; outside, the full lookup runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearSegment {
    pub j_lo: f64,
    pub j_hi: f64,
    /// J is clamped to `j_floor..=j_ceil` (infinite where no edge is held).
    pub j_floor: f64,
    pub j_ceil: f64,
    /// J below this is below the tabulated data (flagged; the first tabulated J).
    pub j_below: f64,
    pub ct0: f64,
    pub ct1: f64,
    pub cp0: f64,
    pub cp1: f64,
}

impl LinearSegment {
    /// A segment that contains no J (always use the full lookup).
    pub const EMPTY: Self = Self {
        j_lo: f64::INFINITY,
        j_hi: f64::NEG_INFINITY,
        j_floor: f64::NEG_INFINITY,
        j_ceil: f64::INFINITY,
        j_below: f64::NEG_INFINITY,
        ct0: 0.0,
        ct1: 0.0,
        cp0: 0.0,
        cp1: 0.0,
    };

    /// `clamp(j, j_floor, j_ceil)`, the J the coefficients are linear in.
    /// Written with comparisons, not `f64::max`/`min`, whose sign of a zero
    /// result is unspecified (it differs between debug and release builds,
    /// and a -0 against a +0 can change later results through `atan2`).
    #[inline(always)]
    pub fn clamped(&self, j: f64) -> f64 {
        clamp_j(j, self.j_floor, self.j_ceil)
    }

    /// The coefficients at `j` on this piece (meaningful for `j_lo <= j <= j_hi`).
    #[inline(always)]
    pub fn at(&self, j: f64) -> Coefficients {
        let x = self.clamped(j);
        Coefficients {
            ct: self.ct0 + self.ct1 * x,
            cp: self.cp0 + self.cp1 * x,
            below_data: j < self.j_below,
        }
    }

    /// The same function of J on `j_lo..=j_hi` around `j` without a clamp
    /// (the part of the piece on `j`'s side of each held edge).
    fn unclamped(mut self, j: f64) -> Self {
        if self.j_floor > f64::NEG_INFINITY {
            if j < self.j_floor {
                self = self.held_at(self.j_floor);
                self.j_hi = self.j_floor;
            } else {
                self.j_lo = self.j_floor;
            }
            self.j_floor = f64::NEG_INFINITY;
        }
        if self.j_ceil < f64::INFINITY {
            if j > self.j_ceil {
                self = self.held_at(self.j_ceil);
                self.j_lo = self.j_ceil;
            } else {
                self.j_hi = self.j_ceil;
            }
            self.j_ceil = f64::INFINITY;
        }
        self
    }

    /// This piece made constant at its value at `j`.
    fn held_at(self, j: f64) -> Self {
        Self {
            ct0: self.ct0 + self.ct1 * j,
            ct1: 0.0,
            cp0: self.cp0 + self.cp1 * j,
            cp1: 0.0,
            ..self
        }
    }
}

/// `j` clamped to `floor..=ceil` by comparisons (`j` itself when inside, a
/// -0 kept), the same in every build; see [`LinearSegment::clamped`].
#[inline(always)]
pub(crate) fn clamp_j(j: f64, floor: f64, ceil: f64) -> f64 {
    if j < floor {
        floor
    } else if j > ceil {
        ceil
    } else {
        j
    }
}

impl RpmBlock {
    /// Row i with j[i] <= j < j[i+1], if j is inside the rows.
    fn row(&self, j: f64) -> Option<usize> {
        let n = self.j.len();
        if n < 2 || !(j >= self.j0 && j < self.j[n - 1]) {
            return None;
        }
        let mut i = (((j - self.j0) * self.inv_step) as usize).min(n - 2);
        while i > 0 && self.j[i] > j {
            i -= 1;
        }
        while i + 2 < n && self.j[i + 1] <= j {
            i += 1;
        }
        Some(i)
    }

    /// This block's piece around a finite `j`, the held edges included
    /// (see [`LinearSegment`]); `None` for a non-finite `j`.
    fn piece_around(&self, j: f64) -> Option<LinearSegment> {
        let n = self.j.len();
        if !j.is_finite() {
            return None;
        }
        let inf = f64::INFINITY;
        if n == 1 {
            return Some(LinearSegment {
                j_lo: -inf,
                j_hi: inf,
                j_floor: -inf,
                j_ceil: inf,
                j_below: self.j0,
                ct0: self.ct[0],
                ct1: 0.0,
                cp0: self.cp[0],
                cp1: 0.0,
            });
        }
        let i = if j < self.j0 {
            0
        } else {
            self.row(j).unwrap_or(n - 2)
        };
        let dj = self.j[i + 1] - self.j[i];
        let ct1 = (self.ct[i + 1] - self.ct[i]) / dj;
        let cp1 = (self.cp[i + 1] - self.cp[i]) / dj;
        let (first, last) = (i == 0, i == n - 2);
        Some(LinearSegment {
            j_lo: if first { -inf } else { self.j[i] },
            j_hi: if last { inf } else { self.j[i + 1] },
            j_floor: if first { self.j[i] } else { -inf },
            j_ceil: if last { self.j[i + 1] } else { inf },
            j_below: self.j0,
            ct0: self.ct[i] - ct1 * self.j[i],
            ct1,
            cp0: self.cp[i] - cp1 * self.j[i],
            cp1,
        })
    }
}

/// A propeller table: blocks at strictly increasing rpm.
#[derive(Clone, Debug, PartialEq)]
pub struct PropellerTable {
    pub blocks: Vec<RpmBlock>,
}

/// The two tabulated rpms around an operating rpm and the weight of the upper one.
/// Motor speed is held over a step, so this is found once per step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RpmBracket {
    lo: usize,
    hi: usize,
    w_hi: f64,
}

impl PropellerTable {
    /// Builds a table from blocks, sorting nothing: rpm must strictly increase.
    pub fn new(blocks: Vec<RpmBlock>, source: &str) -> Result<Self, ModelError> {
        if blocks.is_empty() {
            return Err(ModelError::PropellerData {
                source_name: source.to_owned(),
                line: 0,
                message: "no rpm blocks found".into(),
            });
        }
        for pair in blocks.windows(2) {
            if pair[1].rpm <= pair[0].rpm {
                return Err(ModelError::PropellerData {
                    source_name: source.to_owned(),
                    line: 0,
                    message: format!(
                        "rpm blocks must strictly increase, got {} after {}",
                        pair[1].rpm, pair[0].rpm
                    ),
                });
            }
        }
        Ok(Self { blocks })
    }

    /// Tabulated rpm range (first, last).
    pub fn rpm_range(&self) -> (f64, f64) {
        (self.blocks[0].rpm, self.blocks[self.blocks.len() - 1].rpm)
    }

    /// Finds the tabulated rpms around `rpm`, holding the nearest one outside the range.
    #[inline]
    pub fn bracket(&self, rpm: f64) -> RpmBracket {
        let b = &self.blocks;
        let last = b.len() - 1;
        // NaN compares false everywhere and lands on the first block.
        if !(rpm > b[0].rpm) {
            return RpmBracket {
                lo: 0,
                hi: 0,
                w_hi: 0.0,
            };
        }
        if rpm >= b[last].rpm {
            return RpmBracket {
                lo: last,
                hi: last,
                w_hi: 0.0,
            };
        }
        let hi = b.partition_point(|blk| blk.rpm <= rpm);
        let lo = hi - 1;
        RpmBracket {
            lo,
            hi,
            w_hi: (rpm - b[lo].rpm) / (b[hi].rpm - b[lo].rpm),
        }
    }

    /// Coefficients at advance ratio `j` within a bracket from [`Self::bracket`].
    #[inline(always)]
    pub fn at_bracket(&self, bracket: RpmBracket, j: f64) -> Coefficients {
        let (ct_lo, cp_lo, below) = self.blocks[bracket.lo].at(j);
        if bracket.w_hi == 0.0 {
            return Coefficients {
                ct: ct_lo,
                cp: cp_lo,
                below_data: below,
            };
        }
        let (ct_hi, cp_hi, below_hi) = self.blocks[bracket.hi].at(j);
        let w = bracket.w_hi;
        Coefficients {
            ct: ct_lo + w * (ct_hi - ct_lo),
            cp: cp_lo + w * (cp_hi - cp_lo),
            below_data: below || below_hi,
        }
    }

    /// The linear piece of the table around advance ratio `j` at a held rpm,
    /// the held edges included ([`LinearSegment::EMPTY`] for a non-finite `j`).
    pub fn segment(&self, bracket: RpmBracket, j: f64) -> LinearSegment {
        let Some(mut a) = self.blocks[bracket.lo].piece_around(j) else {
            return LinearSegment::EMPTY;
        };
        if bracket.w_hi == 0.0 {
            return a;
        }
        let Some(mut b) = self.blocks[bracket.hi].piece_around(j) else {
            return LinearSegment::EMPTY;
        };
        if a.j_floor != b.j_floor || a.j_ceil != b.j_ceil {
            // The two blocks hold their edges at different J: one clamp cannot
            // serve both, so take the plain linear part around j of each.
            a = a.unclamped(j);
            b = b.unclamped(j);
        }
        let w = bracket.w_hi;
        LinearSegment {
            j_lo: a.j_lo.max(b.j_lo),
            j_hi: a.j_hi.min(b.j_hi),
            j_floor: a.j_floor,
            j_ceil: a.j_ceil,
            j_below: a.j_below.max(b.j_below),
            ct0: a.ct0 + w * (b.ct0 - a.ct0),
            ct1: a.ct1 + w * (b.ct1 - a.ct1),
            cp0: a.cp0 + w * (b.cp0 - a.cp0),
            cp1: a.cp1 + w * (b.cp1 - a.cp1),
        }
    }

    /// Coefficients at (J, rpm), bilinear with edges held.
    pub fn at(&self, j: f64, rpm: f64) -> Coefficients {
        self.at_bracket(self.bracket(rpm), j)
    }
}

/// How a propeller's coefficients are found.
#[derive(Clone, Debug, PartialEq)]
pub enum PropellerKind {
    /// Tabulated against (rpm, J).
    Table(Arc<PropellerTable>),
    /// Constant coefficients, no J or rpm dependence.
    Constant { ct: f64, cp: f64 },
}

/// A propeller: a name, a diameter and its coefficients.
///
/// A pusher (the APC 9x4.5MRP) is the tractor's mirror image spinning the
/// other way; APC publishes no separate file for it, so it uses the same
/// coefficients and only the motor's spin changes.
#[derive(Clone, Debug, PartialEq)]
pub struct Propeller {
    pub name: String,
    pub diameter_m: f64,
    pub kind: PropellerKind,
}

impl Propeller {
    /// A constant-coefficient propeller.
    pub fn constant(diameter_m: f64, ct: f64, cp: f64) -> Result<Self, ModelError> {
        crate::error::positive("propeller.diameter_m", diameter_m)?;
        crate::error::positive("propeller.ct", ct)?;
        crate::error::positive("propeller.cp", cp)?;
        Ok(Self {
            name: format!("constant ct={ct} cp={cp}"),
            diameter_m,
            kind: PropellerKind::Constant { ct, cp },
        })
    }

    /// Coefficients at advance ratio `j` and speed `rpm`.
    pub fn coefficients(&self, j: f64, rpm: f64) -> Coefficients {
        match &self.kind {
            PropellerKind::Table(t) => t.at(j, rpm),
            PropellerKind::Constant { ct, cp } => Coefficients {
                ct: *ct,
                cp: *cp,
                below_data: false,
            },
        }
    }

    /// Static (J = 0) coefficients at `rpm`.
    pub fn static_coefficients(&self, rpm: f64) -> Coefficients {
        self.coefficients(0.0, rpm)
    }

    /// Static (J = 0) thrust at `rpm`, N: `CT rho n^2 D^4` (eq. 8).
    pub fn static_thrust_n(&self, rho_kg_m3: f64, rpm: f64) -> f64 {
        let n = rpm / 60.0;
        self.static_coefficients(rpm).ct * rho_kg_m3 * n * n * self.diameter_m.powi(4)
    }

    /// Static torque-to-thrust ratio at `rpm`, m: `T_q = CP D / (2 pi CT)` (eq. 17).
    pub fn torque_to_thrust_m(&self, rpm: f64) -> f64 {
        let c = self.static_coefficients(rpm);
        c.cp * self.diameter_m / (std::f64::consts::TAU * c.ct)
    }

    /// The rpm range where the data is valid; `None` for constant coefficients.
    pub fn rpm_range(&self) -> Option<(f64, f64)> {
        match &self.kind {
            PropellerKind::Table(t) => Some(t.rpm_range()),
            PropellerKind::Constant { .. } => None,
        }
    }
}

//! Body axes by name, and one value per axis. The roll, pitch and yaw axes
//! are body x, y and z (FRD); their rates are p, q and r.

use std::ops::{Index, IndexMut};

use glam::DVec3;
use serde::Serialize;

use crate::names::{named_impls, Named};

/// A body axis: roll about x, pitch about y, yaw about z.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Axis {
    Roll,
    Pitch,
    Yaw,
}

impl Named for Axis {
    const WHAT: &'static str = "axis";
    const ALL: &'static [Self] = &Axis::ALL;

    fn key(self) -> &'static str {
        match self {
            Axis::Roll => "roll",
            Axis::Pitch => "pitch",
            Axis::Yaw => "yaw",
        }
    }
}

named_impls!(Axis);

impl Axis {
    pub const ALL: [Axis; 3] = [Axis::Roll, Axis::Pitch, Axis::Yaw];

    /// 0 for x (roll), 1 for y (pitch), 2 for z (yaw).
    pub fn index(self) -> usize {
        match self {
            Axis::Roll => 0,
            Axis::Pitch => 1,
            Axis::Yaw => 2,
        }
    }

    /// The body rate about this axis: `p`, `q` or `r`.
    pub fn rate_symbol(self) -> &'static str {
        match self {
            Axis::Roll => "p",
            Axis::Pitch => "q",
            Axis::Yaw => "r",
        }
    }

    /// The component of a body-axis vector about this axis.
    pub fn of(self, v: DVec3) -> f64 {
        v[self.index()]
    }
}

/// One value per body axis.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct PerAxis<T> {
    pub roll: T,
    pub pitch: T,
    pub yaw: T,
}

impl<T> PerAxis<T> {
    /// The value of `f` for each axis.
    pub fn from_fn(mut f: impl FnMut(Axis) -> T) -> Self {
        Self {
            roll: f(Axis::Roll),
            pitch: f(Axis::Pitch),
            yaw: f(Axis::Yaw),
        }
    }

    /// `(axis, value)` for roll, pitch and yaw.
    pub fn iter(&self) -> impl Iterator<Item = (Axis, &T)> {
        Axis::ALL.into_iter().map(move |a| (a, &self[a]))
    }

    /// Each value through `f`.
    pub fn map<U>(&self, mut f: impl FnMut(&T) -> U) -> PerAxis<U> {
        PerAxis::from_fn(|a| f(&self[a]))
    }
}

impl<T: Copy> PerAxis<T> {
    /// `[roll, pitch, yaw]`.
    pub fn to_array(self) -> [T; 3] {
        [self.roll, self.pitch, self.yaw]
    }
}

impl<T> Index<Axis> for PerAxis<T> {
    type Output = T;

    fn index(&self, a: Axis) -> &T {
        match a {
            Axis::Roll => &self.roll,
            Axis::Pitch => &self.pitch,
            Axis::Yaw => &self.yaw,
        }
    }
}

impl<T> IndexMut<Axis> for PerAxis<T> {
    fn index_mut(&mut self, a: Axis) -> &mut T {
        match a {
            Axis::Roll => &mut self.roll,
            Axis::Pitch => &mut self.pitch,
            Axis::Yaw => &mut self.yaw,
        }
    }
}

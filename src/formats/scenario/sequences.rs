//! Input sequences in files and links: `[[run.steps]]` on one channel,
//! `[[run.doublets]]` and `[[run.chirps]]`, each with `motor = N` (1-based)
//! or `axis = "roll" | "pitch" | "yaw" | "thrust"`, and the amplitude in
//! the channel's unit under its own key (`amplitude_rpm`, `amplitude_n_m`,
//! `amplitude_n`). The shapes are in [`crate::physics::sequences`].

use serde::{Deserialize, Serialize};

use crate::formats::FormatError;
use crate::physics::sequences::{Channel, DriveAxis, Sequence, Shape};

/// One row of `[[run.steps]]`, `[[run.doublets]]` or `[[run.chirps]]`
/// (chirps add `start_hz` and `end_hz`). A step row may instead hold
/// `delta_rpm`, one value per motor (the older form).
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SequenceFile {
    pub start_s: f64,
    pub duration_s: f64,
    /// A step on every motor at once, rpm per motor (steps only, without `motor` or `axis`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub delta_rpm: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motor: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axis: Option<DriveAxis>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude_rpm: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude_n_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude_n: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start_hz: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end_hz: Option<f64>,
}

/// The three tables together, as a share link carries them
/// (`"sequences": {"doublets": [...]}`), with the scenario file's key names.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct SequenceTables {
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub steps: Vec<SequenceFile>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub doublets: Vec<SequenceFile>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub chirps: Vec<SequenceFile>,
}

/// Which table a sequence sits in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Table {
    Steps,
    Doublets,
    Chirps,
}

impl Table {
    fn key(self) -> &'static str {
        match self {
            Table::Steps => "steps",
            Table::Doublets => "doublets",
            Table::Chirps => "chirps",
        }
    }
}

/// The most sequences one run (or link) holds.
pub const MAX_SEQUENCES: usize = 64;

impl SequenceFile {
    /// The sequence this row of `table` (at `field`, e.g. `run.chirps[0]`)
    /// describes, for a vehicle of `motors` motors at step `dt_s`; errors name the key.
    pub fn to_sequence(
        &self,
        table: Table,
        field: &str,
        motors: usize,
        dt_s: f64,
    ) -> Result<Sequence, FormatError> {
        if self.delta_rpm.is_some() {
            return Err(FormatError::key(
                format!("{field}.delta_rpm"),
                "only a [[run.steps]] row without `motor` or `axis` takes delta_rpm",
            ));
        }
        let channel = match (self.motor, self.axis) {
            (Some(_), Some(_)) => {
                return Err(FormatError::key(
                    format!("{field}.axis"),
                    "give `motor` or `axis`, not both",
                ))
            }
            (None, None) => {
                return Err(FormatError::key(
                    format!("{field}.motor"),
                    "give `motor = N` (1-based) or `axis = \"roll\" | \"pitch\" | \"yaw\" | \"thrust\"`",
                ))
            }
            (Some(0), None) => {
                return Err(FormatError::key(
                    format!("{field}.motor"),
                    "motors are numbered from 1",
                ))
            }
            (Some(m), None) => Channel::Motor(m - 1),
            (None, Some(a)) => Channel::Axis(a),
        };
        let given = [
            ("amplitude_rpm", self.amplitude_rpm),
            ("amplitude_n_m", self.amplitude_n_m),
            ("amplitude_n", self.amplitude_n),
        ];
        let want = channel.amplitude_key();
        let mut amplitude = None;
        for (key, v) in given {
            match (key == want, v) {
                (true, v) => amplitude = v,
                (false, Some(_)) => {
                    return Err(FormatError::key(
                        format!("{field}.{key}"),
                        format!("{} takes `{want}` ({})", channel.label(), channel.unit()),
                    ))
                }
                (false, None) => {}
            }
        }
        let Some(amplitude) = amplitude else {
            return Err(FormatError::key(
                format!("{field}.{want}"),
                format!("missing: the amplitude in {}", channel.unit()),
            ));
        };
        let shape = match (table, self.start_hz, self.end_hz) {
            (Table::Chirps, Some(start_hz), Some(end_hz)) => Shape::Chirp { start_hz, end_hz },
            (Table::Chirps, None, _) => {
                return Err(FormatError::key(
                    format!("{field}.start_hz"),
                    "missing: a chirp's start frequency",
                ))
            }
            (Table::Chirps, _, None) => {
                return Err(FormatError::key(
                    format!("{field}.end_hz"),
                    "missing: a chirp's end frequency",
                ))
            }
            (_, Some(_), _) | (_, _, Some(_)) => {
                let key = if self.start_hz.is_some() {
                    "start_hz"
                } else {
                    "end_hz"
                };
                return Err(FormatError::key(
                    format!("{field}.{key}"),
                    "only chirps have frequencies",
                ));
            }
            (Table::Steps, None, None) => Shape::Step,
            (Table::Doublets, None, None) => Shape::Doublet,
        };
        let s = Sequence {
            shape,
            channel,
            start_s: self.start_s,
            duration_s: self.duration_s,
            amplitude,
        };
        s.validate(field, motors, dt_s)?;
        Ok(s)
    }

    /// The file row of `s`, and its table.
    pub fn from_sequence(s: &Sequence) -> (Table, SequenceFile) {
        let mut f = SequenceFile {
            start_s: s.start_s,
            duration_s: s.duration_s,
            ..Default::default()
        };
        match s.channel {
            Channel::Motor(i) => {
                f.motor = Some(i + 1);
                f.amplitude_rpm = Some(s.amplitude);
            }
            Channel::Axis(a) => {
                f.axis = Some(a);
                if a == DriveAxis::Thrust {
                    f.amplitude_n = Some(s.amplitude);
                } else {
                    f.amplitude_n_m = Some(s.amplitude);
                }
            }
        }
        let table = match s.shape {
            Shape::Step => Table::Steps,
            Shape::Doublet => Table::Doublets,
            Shape::Chirp { start_hz, end_hz } => {
                f.start_hz = Some(start_hz);
                f.end_hz = Some(end_hz);
                Table::Chirps
            }
        };
        (table, f)
    }
}

impl SequenceTables {
    /// Every row as a sequence (steps, then doublets, then chirps), checked;
    /// errors name `{prefix}.doublets[i].key`.
    pub fn to_sequences(
        &self,
        prefix: &str,
        motors: usize,
        dt_s: f64,
    ) -> Result<Vec<Sequence>, FormatError> {
        let total = self.steps.len() + self.doublets.len() + self.chirps.len();
        if total > MAX_SEQUENCES {
            return Err(FormatError::key(
                prefix,
                format!("at most {MAX_SEQUENCES} input sequences, got {total}"),
            ));
        }
        let mut out = Vec::with_capacity(total);
        for (table, rows) in [
            (Table::Steps, &self.steps),
            (Table::Doublets, &self.doublets),
            (Table::Chirps, &self.chirps),
        ] {
            for (i, r) in rows.iter().enumerate() {
                let field = format!("{prefix}.{}[{i}]", table.key());
                out.push(r.to_sequence(table, &field, motors, dt_s)?);
            }
        }
        Ok(out)
    }

    /// The tables of `sequences`, each in its shape's table, in order.
    pub fn from_sequences(sequences: &[Sequence]) -> Self {
        let mut t = Self::default();
        for s in sequences {
            let (table, row) = SequenceFile::from_sequence(s);
            match table {
                Table::Steps => t.steps.push(row),
                Table::Doublets => t.doublets.push(row),
                Table::Chirps => t.chirps.push(row),
            }
        }
        t
    }

    /// Whether a step row is the older all-motor form (`delta_rpm` and no channel).
    pub fn is_all_motor_step(row: &SequenceFile) -> bool {
        row.delta_rpm.is_some()
            && row.motor.is_none()
            && row.axis.is_none()
            && row.amplitude_rpm.is_none()
            && row.amplitude_n_m.is_none()
            && row.amplitude_n.is_none()
    }

    pub fn is_empty(&self) -> bool {
        self.steps.is_empty() && self.doublets.is_empty() && self.chirps.is_empty()
    }
}

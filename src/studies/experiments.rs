//! The paper's experiments (Sections IV and V) as scenarios, and their metrics.
//!
//! Every experiment starts from the computed trim (level and still) and adds
//! the paper's rpm deltas on top: the paper's absolute speeds came from its
//! own propeller numbers and do not hover the Table 1 vehicle with the APC
//! data (MODEL.md, "The paper's experiments").

use glam::DVec3;

use crate::physics::names::{named_impls, Named};
use crate::physics::Axis;

use crate::physics::dynamics::State;
use crate::physics::frames::VehiclePreset;
use crate::physics::presets::{Preset, VTAIL_YAW_MASS_KG};
use crate::physics::propeller::Propeller;
use crate::physics::run::{BaseRpm, Disturbance, Pulse, RunSpec, Scenario};
use crate::physics::sim::StepRecord;
use crate::physics::vehicle::Environment;

/// One of the paper's manoeuvres.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Experiment {
    /// Trim only.
    Hover,
    /// t = 1 s: M1, M2 +1000 rpm, M3, M4 -1000 rpm for 0.06 s (Figs. 4, 5).
    Yaw,
    /// t = 1 s: rear M2, M4 +50 rpm, front M1, M3 -50 rpm for 0.06 s (Figs. 6, 7).
    Pitch,
    /// t = 1 s: left M2, M3 +50 rpm, right M1, M4 -50 rpm for 0.06 s (Figs. 8, 9).
    Roll,
    /// t = 0.5 s: 0.1 N m about body x for 0.016 s (Section IV, dihedral).
    Disturbance,
}

impl Named for Experiment {
    const WHAT: &'static str = "experiment";
    const ALL: &'static [Self] = &Experiment::ALL;

    fn key(self) -> &'static str {
        match self {
            Experiment::Hover => "hover",
            Experiment::Yaw => "yaw",
            Experiment::Pitch => "pitch",
            Experiment::Roll => "roll",
            Experiment::Disturbance => "disturbance",
        }
    }
}

named_impls!(Experiment);

impl Experiment {
    pub const ALL: [Experiment; 5] = [
        Experiment::Hover,
        Experiment::Yaw,
        Experiment::Pitch,
        Experiment::Roll,
        Experiment::Disturbance,
    ];

    /// The CLI name: `hover`, `yaw`, `pitch`, `roll`, `disturbance`.
    pub fn key(self) -> &'static str {
        Named::key(self)
    }

    /// Parses a key; `str::parse` gives the error.
    pub fn from_key(key: &str) -> Option<Self> {
        key.parse().ok()
    }

    /// The manoeuvres the app replays (all but hover).
    pub const MANOEUVRES: [Experiment; 4] = [
        Experiment::Yaw,
        Experiment::Pitch,
        Experiment::Roll,
        Experiment::Disturbance,
    ];

    /// Per-motor rpm deltas (M1..M4) of the manoeuvre, if it is an rpm pulse.
    pub fn delta_rpm(self) -> Option<[f64; 4]> {
        match self {
            Experiment::Yaw => Some([1000.0, 1000.0, -1000.0, -1000.0]),
            Experiment::Pitch => Some([-50.0, 50.0, -50.0, 50.0]),
            Experiment::Roll => Some([-50.0, 50.0, 50.0, -50.0]),
            Experiment::Hover | Experiment::Disturbance => None,
        }
    }

    /// When the input starts, s.
    pub fn input_start_s(self) -> f64 {
        match self {
            Experiment::Disturbance => 0.5,
            _ => 1.0,
        }
    }

    /// How long the input lasts, s.
    pub fn input_duration_s(self) -> f64 {
        match self {
            Experiment::Disturbance => 0.016,
            Experiment::Hover => 0.0,
            _ => 0.06,
        }
    }

    /// The body axis the manoeuvre turns about.
    pub fn axis(self) -> Axis {
        match self {
            Experiment::Roll | Experiment::Disturbance | Experiment::Hover => Axis::Roll,
            Experiment::Pitch => Axis::Pitch,
            Experiment::Yaw => Axis::Yaw,
        }
    }

    /// Run length, s.
    pub fn duration_s(self) -> f64 {
        match self {
            Experiment::Hover => 2.0,
            Experiment::Disturbance => 4.0,
            _ => 3.0,
        }
    }
}

/// Window after the input's start in which the peak rate is taken, s. The
/// uncontrolled vehicles keep turning after a pulse, and the asymmetric ones
/// later diverge through coupling; half a second holds the manoeuvre's own
/// response (the pulse is 0.06 s) and none of the later divergence.
pub const PEAK_WINDOW_S: f64 = 0.5;

/// The scenario of `experiment` on `preset` with `propeller`, from trim.
pub fn scenario(preset: Preset, experiment: Experiment, propeller: &Propeller) -> Scenario {
    let mut vehicle = preset.vehicle(propeller);
    if preset == Preset::VTail && experiment == Experiment::Yaw {
        vehicle.mass_kg = VTAIL_YAW_MASS_KG;
    }
    let steps = experiment
        .delta_rpm()
        .map(|d| Pulse {
            start_s: experiment.input_start_s(),
            duration_s: experiment.input_duration_s(),
            value: d.to_vec(),
        })
        .into_iter()
        .collect();
    let disturbances = (experiment == Experiment::Disturbance)
        .then(|| Pulse {
            start_s: experiment.input_start_s(),
            duration_s: experiment.input_duration_s(),
            value: Disturbance {
                torque_body_n_m: DVec3::new(0.1, 0.0, 0.0),
                force_body_n: DVec3::ZERO,
            },
        })
        .into_iter()
        .collect();
    Scenario {
        name: format!("{}-{}", preset.key(), experiment.key()),
        vehicle,
        environment: Environment::default(),
        initial: State::default(),
        controller: None,
        run: RunSpec {
            duration_s: experiment.duration_s(),
            dt_s: 0.001,
            base_rpm: BaseRpm::Trim,
            steps,
            disturbances,
            setpoints: vec![],
            sequences: vec![],
            failures: vec![],
        },
    }
}

/// The scenario of `experiment` on any built-in vehicle, from trim. The
/// paper's presets get [`scenario`]; a frame gets hover and the disturbance
/// (a torque, which means the same on any frame), and the paper's rpm
/// pulses only where its motors are in the paper's order
/// ([`crate::physics::frames::Frame::has_paper_layout`]). Errors say which experiments it takes.
pub fn vehicle_scenario(
    preset: VehiclePreset,
    experiment: Experiment,
    propeller: &Propeller,
) -> Result<Scenario, String> {
    let frame = match preset {
        VehiclePreset::Paper(p) => return Ok(scenario(p, experiment, propeller)),
        VehiclePreset::Frame(f) => f,
    };
    if experiment.delta_rpm().is_some() && !frame.has_paper_layout() {
        return Err(format!(
            "{experiment}: the paper's rpm pulses name motors M1..M4 in the paper's order, \
             which {frame} does not have; use hover or disturbance"
        ));
    }
    let mut sc = scenario(Preset::Normal, experiment, propeller);
    sc.vehicle = frame.vehicle(propeller);
    sc.name = format!("{}-{}", frame, experiment.key());
    Ok(sc)
}

/// The comment a written built-in scenario starts with: what vehicle it is.
pub fn header_comment(sc: &Scenario, preset: VehiclePreset) -> String {
    match preset {
        VehiclePreset::Paper(_) => format!(
            "# Tiltlab built-in scenario `{}`: the paper's Table 1 vehicle with the APC 9x4.5MR table,\n\
             # base speeds from the computed trim, the paper's deltas on top.\n",
            sc.name
        ),
        VehiclePreset::Frame(f) => format!(
            "# Tiltlab built-in scenario `{}`: {} ({}),\n\
             # 0.3 kg per motor, the APC 9x4.5MR table, base speeds from the computed trim.\n",
            sc.name,
            f.label(),
            f.describe()
        ),
    }
}

/// Peak absolute body rate about `axis` in `[t0, t0 + window]`, rad/s.
pub fn peak_rate(records: &[StepRecord], axis: Axis, t0_s: f64, window_s: f64) -> f64 {
    let mut peak = PeakRate::new(axis, t0_s, window_s);
    for r in records {
        peak.push(r);
    }
    peak.peak_rad_s
}

/// [`peak_rate`] kept as the records come (a batch of runs keeps no records).
#[derive(Clone, Copy, Debug)]
pub struct PeakRate {
    axis: Axis,
    t0_s: f64,
    window_s: f64,
    /// The peak so far, rad/s.
    pub peak_rad_s: f64,
}

impl PeakRate {
    pub fn new(axis: Axis, t0_s: f64, window_s: f64) -> Self {
        Self {
            axis,
            t0_s,
            window_s,
            peak_rad_s: 0.0,
        }
    }

    /// [`manoeuvre_peak_rate`]'s window and axis.
    pub fn of_manoeuvre(experiment: Experiment) -> Self {
        Self::new(experiment.axis(), experiment.input_start_s(), PEAK_WINDOW_S)
    }

    pub fn push(&mut self, r: &StepRecord) {
        if r.t_s >= self.t0_s - 1e-9 && r.t_s <= self.t0_s + self.window_s + 1e-9 {
            self.peak_rad_s = self
                .peak_rad_s
                .max(self.axis.of(r.state.rate_body_rad_s).abs());
        }
    }
}

/// The manoeuvre's peak rate about its own axis after its input.
pub fn manoeuvre_peak_rate(experiment: Experiment, records: &[StepRecord]) -> f64 {
    let mut peak = PeakRate::of_manoeuvre(experiment);
    for r in records {
        peak.push(r);
    }
    peak.peak_rad_s
}

/// Runs one experiment and returns every step's record.
pub fn run(
    preset: Preset,
    experiment: Experiment,
    propeller: &Propeller,
) -> Result<(Vec<StepRecord>, crate::physics::run::RunOutcome), crate::physics::ModelError> {
    scenario(preset, experiment, propeller).run_collect(1)
}

/// The paper's comparisons: ratios of peak absolute body rate about each
/// manoeuvre's axis after its input (see [`PEAK_WINDOW_S`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaperRatios {
    pub yaw_rate_ratio_vtail_normal: f64,
    pub yaw_rate_ratio_dihedral_normal: f64,
    pub pitch_rate_ratio_vtail_normal: f64,
    pub pitch_rate_ratio_dihedral_normal: f64,
    pub roll_pitch_rate_ratio_vtail: f64,
}

impl PaperRatios {
    /// Builds the ratios from a peak-rate lookup.
    pub fn from_peaks(peak: impl Fn(Preset, Experiment) -> f64) -> Self {
        use Experiment::*;
        use Preset::*;
        Self {
            yaw_rate_ratio_vtail_normal: peak(VTail, Yaw) / peak(Normal, Yaw),
            yaw_rate_ratio_dihedral_normal: peak(Dihedral, Yaw) / peak(Normal, Yaw),
            pitch_rate_ratio_vtail_normal: peak(VTail, Pitch) / peak(Normal, Pitch),
            pitch_rate_ratio_dihedral_normal: peak(Dihedral, Pitch) / peak(Normal, Pitch),
            roll_pitch_rate_ratio_vtail: peak(VTail, Roll) / peak(VTail, Pitch),
        }
    }

    /// (JSON key, value) pairs.
    pub fn entries(&self) -> [(&'static str, f64); 5] {
        [
            (
                "yaw_rate_ratio_vtail_normal",
                self.yaw_rate_ratio_vtail_normal,
            ),
            (
                "yaw_rate_ratio_dihedral_normal",
                self.yaw_rate_ratio_dihedral_normal,
            ),
            (
                "pitch_rate_ratio_vtail_normal",
                self.pitch_rate_ratio_vtail_normal,
            ),
            (
                "pitch_rate_ratio_dihedral_normal",
                self.pitch_rate_ratio_dihedral_normal,
            ),
            (
                "roll_pitch_rate_ratio_vtail",
                self.roll_pitch_rate_ratio_vtail,
            ),
        ]
    }
}

//! Helpers shared by the physics tests.
#![allow(dead_code)]

use tiltlab::physics::presets::Preset;
use tiltlab::physics::propeller::{Propeller, PropellerKind};
use tiltlab::physics::run::{BaseRpm, RunSpec, Scenario};
use tiltlab::physics::{Environment, State, StepRecord, Vehicle};

/// The paper's nominal constant coefficients (the example file).
pub fn constant_prop() -> Propeller {
    Propeller::constant(0.2286, 0.115, 0.045).unwrap()
}

/// A propeller that makes neither thrust nor torque (a spinning flywheel).
pub fn flywheel_prop() -> Propeller {
    Propeller {
        name: "flywheel".into(),
        diameter_m: 0.2286,
        kind: PropellerKind::Constant { ct: 0.0, cp: 0.0 },
    }
}

pub fn scenario(
    vehicle: Vehicle,
    env: Environment,
    duration_s: f64,
    dt_s: f64,
    base: BaseRpm,
) -> Scenario {
    Scenario {
        name: "test".into(),
        vehicle,
        environment: env,
        initial: State::default(),
        controller: None,
        run: RunSpec {
            duration_s,
            dt_s,
            base_rpm: base,
            steps: vec![],
            disturbances: vec![],
            setpoints: vec![],
            sequences: vec![],
            failures: vec![],
        },
    }
}

pub fn run(sc: &Scenario) -> Vec<StepRecord> {
    let (records, outcome) = sc.run_collect(1).unwrap();
    assert!(
        outcome.stopped.is_none(),
        "run stopped: {:?}",
        outcome.stopped
    );
    records
}

pub fn preset_vehicle(p: Preset, prop: &Propeller) -> Vehicle {
    p.vehicle(prop)
}

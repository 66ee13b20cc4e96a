//! Which motor and which mechanism makes each moment (issue 10, section 1),
//! checked against the paper's explanation of the V-tail's yaw (Section IV.A:
//! "thrust is acting on M2 also along the Y_b axis ... This Y_b component is
//! responsible for the significant higher yawing rate of the V-tail") and
//! MODEL.md ("with this choice [of spins] the side force of the tilted rear
//! motors adds to the drag-torque yaw"), and the cost of tilt.

use glam::DVec3;
use tiltlab::physics::dynamics::quat_from_euler;
use tiltlab::physics::effectiveness::static_power_w;
use tiltlab::physics::moments::{moment_parts, tilt_cost, MomentParts, YawLedger};
use tiltlab::physics::presets::{Preset, VTAIL_TILT_DEG, VTAIL_YAW_MASS_KG};
use tiltlab::physics::trim::trim;
use tiltlab::physics::{Environment, State, Vehicle};
use tiltlab::studies::experiments::Experiment;

fn apc() -> tiltlab::physics::Propeller {
    tiltlab::formats::propeller_csv::apc_9x45mr()
}

/// The paper's yaw input on top of the trim, at rest: (parts at trim, parts with the pulse).
fn yaw_pulse(v: &Vehicle) -> (MomentParts, MomentParts) {
    let env = Environment::default();
    let t = trim(v, &env).unwrap();
    let delta = Experiment::Yaw.delta_rpm().unwrap();
    let pulsed: Vec<f64> = t.rpm.iter().zip(delta).map(|(r, d)| r + d).collect();
    let at = |rpm: &[f64]| {
        moment_parts(v, &env, &State::default(), rpm, DVec3::ZERO, DVec3::ZERO).unwrap()
    };
    (at(&t.rpm), at(&pulsed))
}

/// Yaw (body z) of motors `idx`: (thrust lever, drag torque).
fn yaw_of(p: &MomentParts, idx: &[usize]) -> (f64, f64) {
    idx.iter().fold((0.0, 0.0), |(l, d), &i| {
        (
            l + p.per_motor[i].thrust_lever_n_m.z,
            d + p.per_motor[i].drag_torque_n_m.z,
        )
    })
}

const REAR: [usize; 2] = [1, 3];
const FRONT: [usize; 2] = [0, 2];

#[test]
fn vtail_rear_side_forces_add_to_the_drag_torque_yaw() {
    let prop = apc();
    let (_, normal) = yaw_pulse(&Preset::Normal.vehicle(&prop));
    // The input raises the clockwise pair M1, M2: their reaction turns the
    // body counter-clockwise seen from above, negative yaw in FRD.
    let normal_yaw = normal.total_n_m.z;
    assert!(normal_yaw < 0.0, "normal quad yaw {normal_yaw}");

    let mut v = Preset::VTail.vehicle(&prop);
    v.mass_kg = VTAIL_YAW_MASS_KG;
    let (at_trim, pulsed) = yaw_pulse(&v);
    // At trim the mirror-image rear pair cancels in yaw by each mechanism.
    let (lever0, drag0) = yaw_of(&at_trim, &REAR);
    assert!(
        lever0.abs() < 1e-9 && drag0.abs() < 1e-9,
        "trim: {lever0} {drag0}"
    );
    let (lever, drag) = yaw_of(&pulsed, &REAR);
    // Both rear mechanisms yaw the way the input asks: they add.
    assert!(drag < 0.0, "rear drag-torque yaw {drag}");
    assert!(lever < 0.0, "rear side-force yaw {lever}");
    // The side force (the Y_b component of the thrust) is what makes the
    // V-tail yaw faster: it outweighs the rear drag torques.
    assert!(
        lever.abs() > 3.0 * drag.abs(),
        "lever {lever} vs drag {drag}"
    );
    // The untilted front motors make no thrust yaw.
    let (front_lever, _) = yaw_of(&pulsed, &FRONT);
    assert_eq!(front_lever, 0.0);
    // Each rear motor's side force is F sin(30 deg) at x = -0.2 m.
    for &i in &REAR {
        let s = pulsed.thrust[i];
        let side = s.thrust_n * VTAIL_TILT_DEG.to_radians().sin();
        assert!(
            (s.sideways_n - side).abs() < 1e-12 * side,
            "motor {i}: {}",
            s.sideways_n
        );
        let lever_i = pulsed.per_motor[i].thrust_lever_n_m.z;
        assert!(
            (lever_i.abs() - 0.2 * side).abs() < 1e-12,
            "motor {i}: {lever_i}"
        );
    }
    // Together the V-tail's yaw moment is several times the normal quad's
    // (the paper reports 470 % in yaw rate).
    let ratio = pulsed.total_n_m.z / normal_yaw;
    assert!(ratio > 3.0, "V-tail / normal yaw moment {ratio}");
}

/// The yaw ledger the 3D view shows: the V-tail's rear pair is the tilted
/// group, its side-force and drag-torque yaw are the per-motor parts summed,
/// and the groups plus the rest make the body's yaw moment.
#[test]
fn the_yaw_ledger_groups_the_tilted_motors_and_adds_to_the_yaw_moment() {
    let prop = apc();
    let mut v = Preset::VTail.vehicle(&prop);
    v.mass_kg = VTAIL_YAW_MASS_KG;
    let (_, pulsed) = yaw_pulse(&v);
    let ledger = YawLedger::new(&v, &pulsed);
    assert_eq!(ledger.tilted, vec![false, true, false, true]);
    let (lever, drag) = yaw_of(&pulsed, &REAR);
    assert_eq!(ledger.tilted_sum.side_force_n_m, lever);
    assert_eq!(ledger.tilted_sum.drag_torque_n_m, drag);
    assert_eq!(ledger.upright_sum.side_force_n_m, 0.0);
    let (_, front_drag) = yaw_of(&pulsed, &FRONT);
    assert_eq!(ledger.upright_sum.drag_torque_n_m, front_drag);
    let sum = ledger.tilted_sum.sum_n_m + ledger.upright_sum.sum_n_m + ledger.other_n_m;
    assert!(
        (sum - ledger.total_n_m).abs() <= 1e-12 * ledger.total_n_m.abs(),
        "{sum} vs {}",
        ledger.total_n_m
    );
    assert_eq!(ledger.total_n_m, pulsed.total_n_m.z);
    for (e, m) in ledger.motors.iter().zip(&pulsed.per_motor) {
        assert_eq!(
            e.sum_n_m,
            e.drag_torque_n_m + e.side_force_n_m + e.gyroscopic_n_m
        );
        assert_eq!(e.side_force_n_m, m.thrust_lever_n_m.z);
    }
    // A flat quad has no tilted group: all its yaw is drag torque.
    let flat = Preset::Normal.vehicle(&prop);
    let (_, p) = yaw_pulse(&flat);
    let l = YawLedger::new(&flat, &p);
    assert!(l.tilted.iter().all(|t| !t));
    assert_eq!(l.tilted_sum, Default::default());
    assert_eq!(l.upright_sum.drag_torque_n_m, l.upright_sum.sum_n_m);
}

#[test]
fn the_normal_quads_thrust_makes_no_yaw_even_when_it_turns() {
    let prop = apc();
    let v = Preset::Normal.vehicle(&prop);
    let env = Environment::default();
    let t = trim(&v, &env).unwrap();
    let rpm: Vec<f64> = t
        .rpm
        .iter()
        .enumerate()
        .map(|(i, r)| r + 300.0 * i as f64)
        .collect();
    let state = State {
        velocity_nav_m_s: DVec3::new(2.0, -1.0, 0.5),
        nav_from_body: quat_from_euler(0.3, -0.2, 1.0),
        rate_body_rad_s: DVec3::new(1.0, -2.0, 3.0),
        ..State::default()
    };
    let p = moment_parts(&v, &env, &state, &rpm, DVec3::ZERO, DVec3::ZERO).unwrap();
    for (i, m) in p.per_motor.iter().enumerate() {
        assert_eq!(m.thrust_lever_n_m.z, 0.0, "motor {i}");
        assert!(
            m.thrust_lever_n_m.length() > 0.1,
            "motor {i} levers in roll and pitch"
        );
        // The gyroscopic part is there when the body turns ...
        assert!(
            m.gyroscopic_n_m.length() > 1e-3,
            "motor {i}: {}",
            m.gyroscopic_n_m
        );
        // ... and is perpendicular to the spin axis (-w x h with h along d).
        assert!(m.gyroscopic_n_m.z.abs() < 1e-15);
    }
    // And vanishes when it does not.
    let still = State {
        rate_body_rad_s: DVec3::ZERO,
        ..state
    };
    let q = moment_parts(&v, &env, &still, &rpm, DVec3::ZERO, DVec3::ZERO).unwrap();
    assert!(q.per_motor.iter().all(|m| m.gyroscopic_n_m == DVec3::ZERO));
}

#[test]
fn lift_is_the_thrust_along_up_in_any_attitude() {
    let prop = apc();
    let v = Preset::Dihedral.vehicle(&prop);
    let env = Environment::default();
    let t = trim(&v, &env).unwrap();
    let q = quat_from_euler(0.4, 0.25, -2.0);
    let state = State {
        nav_from_body: q,
        ..State::default()
    };
    let p = moment_parts(&v, &env, &state, &t.rpm, DVec3::ZERO, DVec3::ZERO).unwrap();
    for (m, s) in v.motors.iter().zip(&p.thrust) {
        let f_nav = q * (s.thrust_n * m.thrust_dir_body());
        assert!(
            (s.lift_n - (-f_nav.z)).abs() < 1e-12,
            "{} vs {}",
            s.lift_n,
            -f_nav.z
        );
        let side_nav = q * s.sideways_body_n;
        assert!(
            side_nav.z.abs() < 1e-12,
            "sideways has no vertical part: {side_nav}"
        );
        assert!((s.sideways_n - side_nav.length()).abs() < 1e-12);
    }
}

#[test]
fn tilt_costs_lift_and_hover_power() {
    let prop = apc();
    let env = Environment::default();
    let normal = tilt_cost(&Preset::Normal.vehicle(&prop), &env).unwrap();
    assert!(normal.lift_lost_n.abs() < 1e-9, "{normal:?}");
    assert_eq!(normal.extra_power_w, 0.0);
    for preset in [Preset::Dihedral, Preset::VTail] {
        let v = preset.vehicle(&prop);
        let c = tilt_cost(&v, &env).unwrap();
        let weight = v.mass_kg * env.gravity_m_s2;
        assert!((c.lift_n - weight).abs() < 1e-8 * weight, "{preset}: {c:?}");
        let t = trim(&v, &env).unwrap();
        // Lift lost: each motor's thrust times (1 - the cosine of its axis to the body z).
        let lost: f64 = v
            .motors
            .iter()
            .zip(&t.thrust_n)
            .map(|(m, f)| f * (1.0 + m.thrust_dir_body().z))
            .sum();
        assert!(
            (c.lift_lost_n - lost).abs() < 1e-8,
            "{preset}: {} vs {lost}",
            c.lift_lost_n
        );
        assert!(c.lift_lost_n > 0.05, "{preset}: {c:?}");
        assert_eq!(
            c.hover_power_w,
            static_power_w(&v, env.air_density_kg_m3, &t.rpm)
        );
        assert!(c.untilted_hover_power_w > 0.0);
        assert!(c.extra_power_w > 0.0, "{preset}: {c:?}");
        assert_eq!(c.extra_power_w, c.hover_power_w - c.untilted_hover_power_w);
    }
    // The untilted comparison is the normal quad's hover power.
    let vt = tilt_cost(&Preset::VTail.vehicle(&prop), &env).unwrap();
    assert_eq!(vt.untilted_hover_power_w, normal.hover_power_w);
}

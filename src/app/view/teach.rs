//! The 3D view's teaching layers (View options): each motor's thrust split
//! into lift and a sideways part, the moment parts about the centre of
//! gravity as arrows along the body axes, and the yaw ledger over the view.
//! Every number comes from [`crate::physics::moments`] (the integrator's own
//! terms); nothing here computes a force or a moment.

use egui::Color32;
use glam::{DVec3, Vec3};

use crate::app::panels::moments::{MECHANISMS, MECHANISM_COLOURS};
use crate::app::view::scene::{disc_centre, Mesh, Pose, SceneOptions};
use crate::physics::moments::{MomentParts, YawEntry, YawLedger};
use crate::physics::{State, Vehicle};

/// Colours of the lift and sideways arrows.
pub mod colors {
    /// The lift part, along the navigation frame's up.
    pub const LIFT: [f32; 4] = [0.30, 0.90, 0.35, 1.0];
    /// The sideways part, across up.
    pub const SIDEWAYS: [f32; 4] = [1.0, 0.35, 0.55, 1.0];
}

/// Moment parts smaller than this are not drawn, N m.
const NEGLIGIBLE_N_M: f64 = 1e-5;

fn rgba(c: Color32) -> [f32; 4] {
    c.to_normalized_gamma_f32()
}

/// Each motor's thrust as a lift arrow (along up) and a sideways arrow from
/// its tip to the thrust arrow's tip: the thrust arrow is their sum. A
/// little thicker than the thrust arrow, so an upright motor's shows all lift.
pub fn add_lift_split(
    mesh: &mut Mesh,
    vehicle: &Vehicle,
    state: &State,
    parts: &MomentParts,
    opts: &SceneOptions,
) {
    let pose = Pose::from_state(state);
    for (m, s) in vehicle.motors.iter().zip(&parts.thrust) {
        let from = disc_centre(&pose, m);
        let scale = opts.thrust_scale_m_per_n;
        let lift_tip = from + Vec3::Y * (s.lift_n as f32 * scale);
        let tip = lift_tip + pose.dir(s.sideways_body_n) * scale;
        mesh.arrow(from, lift_tip, 0.007, colors::LIFT);
        mesh.arrow(lift_tip, tip, 0.007, colors::SIDEWAYS);
        mesh.lift_arrows.push((from, lift_tip, tip));
    }
}

/// The moment parts summed over the motors, per mechanism, as arrows along
/// each body axis from the centre of gravity (side by side, one per
/// mechanism, labelled), and the total's arrow in white.
pub fn add_moment_parts(mesh: &mut Mesh, state: &State, parts: &MomentParts, opts: &SceneOptions) {
    let pose = Pose::from_state(state);
    let sum = |f: fn(&crate::physics::moments::MotorMomentParts) -> DVec3| -> DVec3 {
        parts.per_motor.iter().map(f).sum()
    };
    let by_mechanism = [
        sum(|p| p.thrust_lever_n_m),
        sum(|p| p.drag_torque_n_m),
        sum(|p| p.gyroscopic_n_m),
        parts.other_n_m,
    ];
    let axes = [
        (DVec3::X, DVec3::Z, "roll"),
        (DVec3::Y, DVec3::Z, "pitch"),
        (DVec3::Z, DVec3::X, "yaw"),
    ];
    let scale = f64::from(opts.moment_scale_m_per_n_m);
    let mut drawn = 0;
    for (axis, across, name) in axes {
        let rows = by_mechanism
            .iter()
            .enumerate()
            .map(|(k, v)| (MECHANISMS[k], rgba(MECHANISM_COLOURS[k]), v.dot(axis)))
            .chain(std::iter::once((
                "total",
                [1.0, 1.0, 1.0, 1.0],
                parts.total_n_m.dot(axis),
            )));
        for (k, (mechanism, colour, value)) in rows.enumerate() {
            if value.abs() < NEGLIGIBLE_N_M {
                continue;
            }
            let start = across * (0.018 * (k as f64 - 2.0));
            let from = pose.point(start);
            let tip = pose.point(start + axis * (value * scale));
            mesh.arrow(from, tip, 0.003, colour);
            mesh.labels.push((
                tip + (tip - from).normalize_or_zero() * 0.02,
                format!("{name} {mechanism} {value:+.4}"),
            ));
            mesh.moment_arrows
                .push((format!("{name} {mechanism}"), from, tip));
            drawn += 1;
        }
    }
    if drawn == 0 {
        mesh.labels.push((
            pose.point(DVec3::new(0.0, 0.0, -0.08)),
            "moments balanced: every part is under 1e-5 N m".to_owned(),
        ));
    }
}

/// The yaw ledger's text: one row per motor, the tilted and upright motors
/// summed apart, the rest and the total, N m about body z.
pub fn yaw_ledger_text(ledger: &YawLedger) -> String {
    let row = |name: &str, e: &YawEntry| {
        format!(
            "{name:<13}{:>+10.4}{:>+10.4}{:>+10.4}{:>+10.4}\n",
            e.drag_torque_n_m, e.side_force_n_m, e.gyroscopic_n_m, e.sum_n_m
        )
    };
    let mut s = format!(
        "yaw ledger, N m about body z (+: nose to the right)\n{:<13}{:>10}{:>10}{:>10}{:>10}\n",
        "", "drag", "side", "gyro", "sum"
    );
    for (i, (e, tilted)) in ledger.motors.iter().zip(&ledger.tilted).enumerate() {
        let name = format!("M{}{}", i + 1, if *tilted { " tilted" } else { "" });
        s += &row(&name, e);
    }
    if ledger.tilted.iter().any(|t| *t) {
        s += &row("tilted", &ledger.tilted_sum);
    }
    s += &row("upright", &ledger.upright_sum);
    s += &format!(
        "{:<13}{:>40}\n",
        "other",
        format!("{:+.4}", ledger.other_n_m)
    );
    s += &format!("{:<13}{:>40}", "total", format!("{:+.4}", ledger.total_n_m));
    s
}

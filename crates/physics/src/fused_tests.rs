//! The fast paths agree with the reference: the fused map with the per-motor
//! terms (1e-12 of the terms' size), the table's linear pieces (edges held)
//! with the bilinear lookup, and a step's motor outputs, found when asked,
//! with the table at each motor's J at the step's start.

use std::sync::Arc;

use glam::{DQuat, DVec3};

use crate::dynamics::{Held, Model, MotorOutput, Quiet, State};
use crate::presets::Preset;
use crate::propeller::{Propeller, PropellerKind, PropellerTable, RpmBlock};
use crate::sim::{Inputs, Simulator};
use crate::vehicle::{Environment, Vehicle};

/// A small deterministic generator (xorshift64*), uniform in `lo..hi`.
struct Rng(u64);

impl Rng {
    fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }

    fn vec(&mut self, r: f64) -> DVec3 {
        DVec3::new(self.next(-r, r), self.next(-r, r), self.next(-r, r))
    }

    /// Motor speeds, rpm, in the tables' range.
    fn speeds(&mut self, n: usize) -> Vec<f64> {
        (0..n).map(|_| self.next(2000.0, 10_000.0)).collect()
    }

    /// A state somewhere, moving, turning and rotating.
    fn state(&mut self) -> State {
        State {
            position_nav_m: self.vec(10.0),
            velocity_nav_m_s: self.vec(5.0),
            nav_from_body: DQuat::from_scaled_axis(self.vec(1.0)),
            rate_body_rad_s: self.vec(3.0),
        }
    }
}

/// A made-up table: three rpm blocks, rows of different J grids (the middle
/// one starts above J = 0, so its held edge differs from its neighbours').
fn table() -> Propeller {
    let block = |rpm: f64, j0: f64, dj: f64, n: usize| {
        let rows = (0..n)
            .map(|k| {
                let j = j0 + dj * k as f64;
                let ct = 0.12 - 0.05 * j - 0.08 * j * j + 1e-6 * rpm;
                let cp = 0.05 + 0.01 * j - 0.06 * j * j + 2e-7 * rpm;
                (j, ct, cp)
            })
            .collect();
        RpmBlock::new(rpm, rows, "test").unwrap()
    };
    let blocks = vec![
        block(3000.0, 0.0, 0.05, 14),
        block(6000.0, 0.02, 0.07, 10),
        block(9000.0, 0.0, 0.04, 18),
    ];
    Propeller {
        name: "test".into(),
        diameter_m: 0.2286,
        kind: PropellerKind::Table(Arc::new(PropellerTable::new(blocks, "test").unwrap())),
    }
}

#[test]
fn table_pieces_equal_the_bilinear_lookup_with_edges_held() {
    let Propeller {
        kind: PropellerKind::Table(t),
        ..
    } = table()
    else {
        unreachable!()
    };
    let mut rng = Rng(7);
    for _ in 0..20_000 {
        let rpm = rng.next(1000.0, 11_000.0);
        let j = rng.next(-0.6, 1.4);
        let b = t.bracket(rpm);
        let seg = t.segment(b, j);
        assert!(
            seg.j_lo <= j && j <= seg.j_hi,
            "{j} outside its piece {seg:?}"
        );
        // Anywhere on the piece (not only at the J it was found for).
        let k = rng.next(seg.j_lo.max(-2.0), seg.j_hi.min(3.0));
        for j in [j, k] {
            let want = t.at_bracket(b, j);
            let got = seg.at(j);
            assert!(
                (got.ct - want.ct).abs() <= 1e-14,
                "rpm {rpm} J {j}: {got:?} {want:?}"
            );
            assert!(
                (got.cp - want.cp).abs() <= 1e-14,
                "rpm {rpm} J {j}: {got:?} {want:?}"
            );
            assert_eq!(got.below_data, want.below_data, "rpm {rpm} J {j}");
        }
    }
}

/// The default air with a steady wind, m/s (navigation axes).
fn windy(wind_nav_m_s: DVec3) -> Environment {
    Environment {
        wind_nav_m_s,
        ..Environment::default()
    }
}

fn vehicles() -> Vec<Vehicle> {
    let prop = table();
    let mut out: Vec<Vehicle> = Preset::ALL.iter().map(|p| p.vehicle(&prop)).collect();
    let constant = Propeller::constant(0.2286, 0.11, 0.045).unwrap();
    out.push(Preset::VTail.vehicle(&constant));
    // A mixed vehicle: one constant propeller among table ones.
    let mut mixed = Preset::Dihedral.vehicle(&prop);
    mixed.motors[2].propeller = constant;
    out.push(mixed);
    out
}

#[test]
fn fused_map_equals_the_per_motor_terms() {
    let env = windy(DVec3::new(1.0, -2.0, 0.5));
    let mut rng = Rng(11);
    let mut used = 0;
    for v in vehicles() {
        let model = Model::new(&v, &env);
        for case in 0..400 {
            let rpm: Vec<f64> = (0..v.motors.len())
                .map(|i| {
                    if case % 17 == 0 && i == 1 {
                        0.0
                    } else {
                        rng.next(1500.0, 10_500.0)
                    }
                })
                .collect();
            let scale_v = if case % 3 == 0 { 0.3 } else { 12.0 };
            let state = State {
                position_nav_m: DVec3::ZERO,
                velocity_nav_m_s: rng.vec(scale_v),
                nav_from_body: DQuat::from_scaled_axis(rng.vec(1.5)),
                rate_body_rad_s: rng.vec(if case % 3 == 0 { 0.2 } else { 8.0 }),
            };
            let mut held = Held::default();
            model.hold(&rpm, DVec3::ZERO, DVec3::ZERO, &mut held);
            // The first stage finds the pieces and builds the map.
            model.derivative_first(&state, &mut held);
            assert!(held.fused_current);
            // Nearby states (as the later RK4 stages see them) and the start itself.
            for k in 0..4 {
                let air = state.nav_from_body.inverse()
                    * (state.velocity_nav_m_s - env.wind_nav_m_s)
                    + rng.vec(if k == 0 { 0.0 } else { 0.05 });
                let w = state.rate_body_rad_s + rng.vec(if k == 0 { 0.0 } else { 0.05 });
                let Some(fused) = held.fused.wrench(air, w) else {
                    continue;
                };
                used += 1;
                let mut terms = Vec::new();
                for (m, h) in model.motors.iter().zip(&held.motors) {
                    terms.push(model.motor_terms::<false>(m, h, air, w));
                }
                let reference = model.motor_wrench_impl(&held, air, w, &mut Quiet);
                let f_scale: f64 = terms.iter().map(|t| t.thrust_body_n.length()).sum();
                let m_scale: f64 = terms
                    .iter()
                    .map(|t| {
                        t.thrust_lever_n_m.length()
                            + t.drag_torque_n_m.length()
                            + t.gyroscopic_n_m.length()
                    })
                    .sum();
                let df = (fused.force_body_n - reference.force_body_n).length();
                let dm = (fused.moment_body_n_m - reference.moment_body_n_m).length();
                assert!(df <= 1e-12 * f_scale.max(1e-300), "force {df} of {f_scale}");
                assert!(
                    dm <= 1e-12 * m_scale.max(1e-300),
                    "moment {dm} of {m_scale}"
                );
            }
        }
    }
    // Most nearby states stay on their pieces, so the comparison ran.
    assert!(used > 3000, "fused map held in only {used} cases");
}

#[test]
fn a_step_by_the_fused_map_stays_with_the_reference_derivative() {
    // The state derivative of the first stage equals the reference's to rounding.
    let env = Environment::default();
    let mut rng = Rng(5);
    for v in vehicles() {
        let model = Model::new(&v, &env);
        for _ in 0..200 {
            let rpm = rng.speeds(v.motors.len());
            let state = rng.state();
            let mut held = Held::default();
            model.hold(&rpm, rng.vec(0.5), rng.vec(0.05), &mut held);
            let fast = model.derivative_first(&state, &mut held);
            // The outputs found afterwards are those of the reference's terms.
            let mut out = vec![MotorOutput::default(); v.motors.len()];
            model.outputs_at(&state, &held, &mut out);
            let quiet = model.derivative_quiet(&state, &held);
            let mut ref_out = vec![MotorOutput::default(); v.motors.len()];
            let reference = model.derivative_reference(&state, &held, &mut ref_out);
            assert_eq!(out, ref_out);
            for d in [fast, quiet] {
                let a = (d.d_velocity - reference.d_velocity).length();
                let b = (d.d_rate - reference.d_rate).length();
                assert!(
                    a <= 1e-12 * (1.0 + reference.d_velocity.length()),
                    "accel {a}"
                );
                assert!(
                    b <= 1e-12 * (1.0 + reference.d_rate.length()),
                    "angular accel {b}"
                );
                assert_eq!(d.d_attitude, reference.d_attitude);
                assert_eq!(d.d_position, reference.d_position);
            }
        }
    }
}

#[test]
fn a_stage_quaternion_off_unit_rotates_as_its_normalised_self() {
    // MODEL.md: inside a step the stage quaternion `q + k dq` is not unit,
    // and vectors are rotated with the normalised one. With wind, so that
    // the airspeed (and through it J, thrust and torque) depends on the
    // rotation too: scaling q changes no force, moment or acceleration
    // (before this was honoured, a 1 % longer q pushed about 2 % harder),
    // and scales the attitude rate `0.5 q (0, w)` with it.
    let env = windy(DVec3::new(3.0, -1.0, 0.5));
    let mut rng = Rng(23);
    for v in vehicles() {
        let model = Model::new(&v, &env);
        for _ in 0..50 {
            let rpm = rng.speeds(v.motors.len());
            let unit = rng.state();
            let mut held = Held::default();
            model.hold(&rpm, DVec3::ZERO, DVec3::ZERO, &mut held);
            let mut out = vec![MotorOutput::default(); v.motors.len()];
            let want = model.derivative_reference(&unit, &held, &mut out);
            for k in [0.97, 1.01, 1.2] {
                let stage = State {
                    nav_from_body: unit.nav_from_body * k,
                    ..unit
                };
                let mut out_k = vec![MotorOutput::default(); v.motors.len()];
                let mut held_k = held.clone();
                let first = model.derivative_first(&stage, &mut held_k);
                let quiet = model.derivative_quiet(&stage, &held_k);
                let reference = model.derivative_reference(&stage, &held, &mut out_k);
                for d in [first, quiet, reference] {
                    let a = (d.d_velocity - want.d_velocity).length();
                    let b = (d.d_rate - want.d_rate).length();
                    assert!(
                        a <= 1e-12 * (1.0 + want.d_velocity.length()),
                        "{k}: accel {a}"
                    );
                    assert!(
                        b <= 1e-12 * (1.0 + want.d_rate.length()),
                        "{k}: angular accel {b}"
                    );
                    let q = d.d_attitude - want.d_attitude * k;
                    assert!(
                        q.length() <= 1e-12 * (1.0 + want.d_attitude.length()),
                        "{k}: dq {q}"
                    );
                }
            }
        }
    }
}

#[test]
fn a_steps_motor_outputs_are_the_table_at_each_motors_j_where_it_started() {
    // A step no longer writes its motors' outputs; `motor_outputs` finds them
    // when asked. They must be the model at the state the step started from:
    // J from that state's airspeed along each motor's axis, CT and CP from
    // the table there, thrust and torque from them; and a change of vehicle
    // (which drops what the step held) keeps them.
    let env = windy(DVec3::new(2.0, -1.0, 0.3));
    let mut rng = Rng(31);
    let mut checked = 0;
    for v in vehicles() {
        let n = v.motors.len();
        let mut sim = Simulator::new(v.clone(), env, 0.001).unwrap();
        sim.reset(rng.state(), &rng.speeds(n));
        let mut inputs = Inputs {
            rpm: rng.speeds(n),
            ..Inputs::default()
        };
        for k in 0..60 {
            if k % 7 == 0 {
                inputs.rpm = rng.speeds(n);
            }
            let before = *sim.state();
            if sim.step(&inputs).is_err() {
                break;
            }
            let got = sim.motor_outputs();
            assert_eq!(got.len(), n);
            let air = before.nav_from_body.inverse() * (before.velocity_nav_m_s - env.wind_nav_m_s);
            for (i, (m, o)) in v.motors.iter().zip(&got).enumerate() {
                let d = m.thrust_dir_body();
                let v_axial = (air + before.rate_body_rad_s.cross(m.position_body_m)).dot(d);
                let dia = m.propeller.diameter_m;
                let n_rev_s = inputs.rpm[i] / 60.0;
                let j = v_axial / (n_rev_s * dia);
                let (ct, cp) = match &m.propeller.kind {
                    PropellerKind::Table(t) => {
                        let c = t.at(j, inputs.rpm[i]);
                        (c.ct, c.cp)
                    }
                    PropellerKind::Constant { ct, cp } => (*ct, *cp),
                };
                let q = env.air_density_kg_m3 * n_rev_s * n_rev_s * dia.powi(4);
                let close = |a: f64, b: f64, what: &str| {
                    assert!(
                        (a - b).abs() <= 1e-11 * (1.0 + b.abs()),
                        "motor {i}, step {k}: {what} {a} against {b}"
                    );
                };
                assert_eq!(o.rpm, inputs.rpm[i]);
                close(o.v_axial_m_s, v_axial, "axial airspeed");
                close(o.j, j, "J");
                close(o.ct, ct, "CT");
                close(o.cp, cp, "CP");
                close(o.thrust_n, ct * q, "thrust");
                close(o.torque_n_m, cp * q * dia / std::f64::consts::TAU, "torque");
                checked += 1;
            }
        }
        // Replacing the vehicle drops what the step held, not its outputs.
        let last = sim.motor_outputs();
        sim.set_vehicle(v.clone()).unwrap();
        assert_eq!(sim.motor_outputs(), last);
        let mut fewer = v.clone();
        fewer.motors.pop();
        sim.set_vehicle(fewer).unwrap();
        assert_eq!(sim.motor_outputs(), last[..n - 1]);
    }
    assert!(checked > 1000, "{checked}");
}

/// The packed step (x, y and z side by side, [`crate::packed`]) gives the
/// kernel's stages' bits wherever it holds, by both instruction sets, and
/// declines where a J leaves its piece (the simulator then takes the
/// stages): vehicles of three to eight motors, wind, body drag and
/// disturbances, over flights that move the pieces.
#[test]
fn the_packed_step_gives_the_stages_bits() {
    use crate::pack::Portable;
    let mut rng = Rng(23);
    let (mut packed, mut declined) = (0, 0);
    for (n, mut v) in vehicles().into_iter().enumerate() {
        if n % 2 == 1 {
            v.options.drag_linear_n_per_m_s = 0.07;
            v.options.drag_quadratic_n_per_m2_s2 = 0.013;
        }
        let env = windy(rng.vec(3.0));
        let mut sim = Simulator::new(v.clone(), env, 0.002).unwrap();
        for flight in 0..6 {
            let mut rpm = rng.speeds(v.motors.len());
            sim.reset(rng.state(), &rpm);
            for step in 0..150 {
                if step % 40 == 0 {
                    rpm = rng.speeds(v.motors.len());
                }
                let inputs = Inputs {
                    rpm: rpm.clone(),
                    force_dist_body_n: if flight % 2 == 0 {
                        rng.vec(0.5)
                    } else {
                        DVec3::ZERO
                    },
                    torque_dist_body_n_m: rng.vec(0.02),
                };
                let mut by_stages = sim.clone();
                by_stages.hold(&inputs);
                let kernel = by_stages.step_by_stages(&inputs);
                sim.hold(&inputs);
                let applies = sim.held.fused_current && sim.held.fused.usable;
                let portable = applies.then(|| sim.packed_step_by(Portable)).flatten();
                #[cfg(target_arch = "x86_64")]
                if let Some(v3) = pulp::x86::V3::try_new().filter(|_| applies) {
                    let avx = sim.packed_step_by(crate::pack::Avx(v3));
                    assert_eq!(avx.map(bits), portable.map(bits), "vehicle {n} step {step}");
                }
                match portable {
                    Some(s) => {
                        packed += 1;
                        assert_eq!(bits(s), bits(*by_stages.state()), "vehicle {n} step {step}");
                    }
                    None => declined += 1,
                }
                let stepped = sim.step(&inputs);
                assert_eq!(stepped.is_ok(), kernel.is_ok());
                assert_eq!(
                    bits(*sim.state()),
                    bits(*by_stages.state()),
                    "vehicle {n} step {step}"
                );
                if stepped.is_err() {
                    break;
                }
            }
        }
    }
    assert!(
        packed > 2500 && declined > 200,
        "{packed} packed, {declined} declined"
    );
}

/// A state's numbers as bits (so that -0 and NaN compare too).
fn bits(s: State) -> [u64; 13] {
    let (p, v, q, w) = (
        s.position_nav_m,
        s.velocity_nav_m_s,
        s.nav_from_body,
        s.rate_body_rad_s,
    );
    [
        p.x, p.y, p.z, v.x, v.y, v.z, q.x, q.y, q.z, q.w, w.x, w.y, w.z,
    ]
    .map(f64::to_bits)
}

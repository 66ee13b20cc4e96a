//! The paper's reported behaviours (MODEL.md, "What the paper reports"), each
//! checked on the model with the shipped APC table, from trim. Where the
//! paper gives only words ("slightly lower"), the bounds say what the words
//! mean and leave room for our data differing from the paper's.

use tiltlab::physics::presets::Preset;
use tiltlab::physics::StepRecord;
use tiltlab::studies::experiments::{self, manoeuvre_peak_rate, Experiment, PaperRatios};

fn records(p: Preset, e: Experiment) -> Vec<StepRecord> {
    let (r, outcome) =
        experiments::run(p, e, &tiltlab::formats::propeller_csv::apc_9x45mr()).unwrap();
    assert!(outcome.stopped.is_none());
    r
}

fn peak(p: Preset, e: Experiment) -> f64 {
    manoeuvre_peak_rate(e, &records(p, e))
}

fn ratios() -> PaperRatios {
    PaperRatios::from_peaks(peak)
}

fn at(records: &[StepRecord], t_s: f64) -> &StepRecord {
    &records[(t_s * 1000.0).round() as usize]
}

#[test]
fn vtail_yaw_rate_is_several_times_the_normal_quad() {
    // Paper: "significantly higher (470 %)". The rear side forces, 0.5 of each
    // rear thrust change at 0.2 m from the centre, add about 3.5 times the
    // drag-torque yaw to it (MODEL.md's spin choice), so the ratio sits near
    // 4.5; with the 1.5 kg V-tail spinning faster it is a little higher. We
    // accept 3.5 to 7: "several times", and the paper's 4.7 inside.
    let r = ratios().yaw_rate_ratio_vtail_normal;
    assert!((3.5..7.0).contains(&r), "{r}");
}

#[test]
fn dihedral_yaw_rate_is_slightly_lower_than_normal() {
    // T_q splits over three axes: cos(14 deg) of each axis is vertical, and the
    // dihedral spins faster at trim; "slightly lower" means 0.9 to 1.
    let r = ratios().yaw_rate_ratio_dihedral_normal;
    assert!((0.9..1.0).contains(&r), "{r}");
}

#[test]
fn normal_quad_pitches_fastest_and_the_vtail_only_slightly_slower() {
    let r = ratios();
    assert!(
        (0.85..1.0).contains(&r.pitch_rate_ratio_vtail_normal),
        "{r:?}"
    );
    assert!(r.pitch_rate_ratio_dihedral_normal < 1.0, "{r:?}");
}

#[test]
fn reversing_every_spin_speeds_the_vtail_pitch_up_contrary_to_the_paper() {
    // The paper says the Y_b part of the rear drag torque helps the pitch and
    // that reversed spins would hurt. That claim is NOT reproduced, and cannot
    // be together with the yaw claim: MODEL.md fixes the spins (M2 clockwise)
    // so that the rear side force adds to the drag-torque yaw. With s = -1 the
    // drag-torque reaction of M2, -s Q d = Q (0, sin 30, -cos 30), has a
    // positive (nose-up) Y_b part, while raising M2's thrust pitches the nose
    // down (r x d has Y_b part -0.2 cos 30 per newton). The two oppose: per
    // newton of rear thrust the drag torque takes back
    // T_q sin 30 / (0.2 cos 30) = 0.0142 * 0.5 / 0.173 = 4 % of the moment,
    // and reversing the spins turns that 4 % into help: about 8 % more rate.
    // docs/model.md shows it (figure extra_vtail_pitch_spins.svg).
    let prop = tiltlab::formats::propeller_csv::apc_9x45mr();
    let paper = peak(Preset::VTail, Experiment::Pitch);
    let mut sc = experiments::scenario(Preset::VTail, Experiment::Pitch, &prop);
    for m in &mut sc.vehicle.motors {
        m.spin = m.spin.reversed();
    }
    let (rev, _) = sc.run_collect(1).unwrap();
    let reversed = manoeuvre_peak_rate(Experiment::Pitch, &rev);
    let gain = reversed / paper;
    assert!(
        (1.01..1.12).contains(&gain),
        "reversed {reversed} vs paper spins {paper}: {gain}"
    );
}

#[test]
fn vtail_rolls_slightly_faster_than_it_pitches() {
    let r = ratios().roll_pitch_rate_ratio_vtail;
    assert!((1.0..1.15).contains(&r), "{r}");
}

#[test]
fn vtail_roll_couples_into_yaw_while_the_normal_quad_does_not() {
    let v = records(Preset::VTail, Experiment::Roll);
    let n = records(Preset::Normal, Experiment::Roll);
    let yaw_v = v
        .iter()
        .map(|r| r.state.euler_rad().yaw.abs())
        .fold(0.0, f64::max);
    let yaw_n = n
        .iter()
        .map(|r| r.state.euler_rad().yaw.abs())
        .fold(0.0, f64::max);
    assert!(yaw_v > 0.05, "V-tail yaw after a roll input: {yaw_v} rad");
    assert!(yaw_n < 1e-9, "normal yaw after a roll input: {yaw_n} rad");
}

#[test]
fn vtail_after_a_yaw_input_drifts_about_x_and_departs_in_pitch() {
    // The rear motors' side forces and their changed axial airspeed (Fig. 5)
    // roll the V-tail and unbalance its pitch; the normal quad does neither.
    let v = records(Preset::VTail, Experiment::Yaw);
    let e = at(&v, 2.0).state.euler_rad();
    assert!(e.roll.abs() > 0.1, "roll at 2 s: {}", e.roll);
    assert!(e.pitch.abs() > 0.05, "pitch at 2 s: {}", e.pitch);
    // The rear motors' axial airspeed rises above the front ones' (Fig. 5).
    let m = &at(&v, 2.0).motors;
    assert!(
        m[1].v_axial_m_s > m[0].v_axial_m_s + 0.3,
        "{} vs {}",
        m[1].v_axial_m_s,
        m[0].v_axial_m_s
    );
}

#[test]
fn dihedral_pitch_returns_without_further_input() {
    // The pitch input leaves a nose-down rate; the dihedral's per-motor
    // inflow differences (Fig. 7) turn it back: the angle passes a minimum
    // and then comes back through zero with no further command.
    let d = records(Preset::Dihedral, Experiment::Pitch);
    let (t_min, min) = d
        .iter()
        .map(|r| (r.t_s, r.state.euler_rad().pitch))
        .fold((0.0, 0.0), |a, b| if b.1 < a.1 { b } else { a });
    assert!(min < -0.05, "{min}");
    let later = d
        .iter()
        .filter(|r| r.t_s > t_min)
        .map(|r| r.state.euler_rad().pitch)
        .fold(f64::MIN, f64::max);
    assert!(
        later > 0.0,
        "the pitch angle should come back through zero (max after the minimum {later})"
    );
    // The normal quad keeps its attitude: no restoring moment.
    let n = records(Preset::Normal, Experiment::Pitch);
    assert!(at(&n, 3.0).state.euler_rad().pitch < -0.1);
}

#[test]
fn dihedral_returns_after_a_roll_disturbance_and_the_swing_grows() {
    let d = records(Preset::Dihedral, Experiment::Disturbance);
    let roll: Vec<f64> = d.iter().map(|r| r.state.euler_rad().roll).collect();
    let first_peak = roll[..2000].iter().copied().fold(f64::MIN, f64::max);
    let swing_back = roll.iter().copied().fold(f64::MAX, f64::min);
    assert!(first_peak > 0.03, "{first_peak}");
    assert!(
        swing_back < -first_peak,
        "swing back {swing_back} should exceed the first peak {first_peak}"
    );
    // The normal quad just keeps the roll it was given.
    let n = records(Preset::Normal, Experiment::Disturbance);
    assert!(n.iter().all(|r| r.state.euler_rad().roll >= -1e-12));
}

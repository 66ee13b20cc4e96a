//! Teaching why it turns: the mixer in the live simulation (the request it
//! makes, flying it from trim, giving the trim back) and the moment-parts
//! and mixer panels in the app.

use tiltlab::app::live::LiveSim;
use tiltlab::physics::control::DEFAULT_MAX_RPM;
use tiltlab::physics::mixer::{mix, MixRequest};
use tiltlab::physics::presets::Preset;

#[test]
fn the_mixer_state_is_the_cores_mix_about_the_trim() {
    let mut live = LiveSim::new(Preset::VTail);
    live.mixer.moment_body_n_m = [0.05, -0.03, 0.01];
    let s = live.mixer_state().expect("the V-tail trims");
    let trim = live.main.trim().unwrap().to_vec();
    let core = mix(
        live.vehicle(),
        live.environment(),
        &trim,
        &MixRequest {
            moment_body_n_m: glam::DVec3::new(0.05, -0.03, 0.01),
            thrust_n: None,
            max_rpm: DEFAULT_MAX_RPM,
        },
    )
    .unwrap();
    assert_eq!(s.rpm, core.rpm);
    assert_eq!(s.fraction, 1.0);
    assert!(s.saturated.iter().all(|x| !x));
    // The full model gives back what was asked for, to the linear mix's accuracy.
    for (got, want) in s.moment_n_m.iter().zip([0.05, -0.03, 0.01]) {
        assert!((got - want).abs() < 0.05 * 0.05, "{got} vs {want}");
    }
    let weight = live.vehicle().mass_kg * live.environment().gravity_m_s2;
    assert!((s.request_thrust_n - weight).abs() < 1e-12);
    // Far beyond the authority: part of it fits and a motor is at its limit.
    live.mixer.moment_body_n_m = [0.0, 0.0, 5.0];
    let s = live.mixer_state().unwrap();
    assert!(s.fraction < 1.0 && s.fraction > 0.0, "{}", s.fraction);
    assert!(s.saturated.iter().any(|x| *x));
    // And it is in getState().
    let j = serde_json::to_value(live.live_state("test")).unwrap();
    assert_eq!(j["mixer"]["fraction"].as_f64(), Some(s.fraction));
    assert_eq!(j["mixer"]["rpm"].as_array().map(Vec::len), Some(4));
}

#[test]
fn flying_the_mix_turns_the_body_as_the_moment_says_then_gives_the_trim_back() {
    let mut live = LiveSim::new(Preset::VTail);
    live.config
        .set_rpm_commands(&[5000.0, 5100.0, 5200.0, 5300.0]);
    live.set_config(live.config.clone()).unwrap();
    let n_n_m = 0.01;
    live.mixer.moment_body_n_m = [0.0, 0.0, n_n_m];
    live.mixer.duration_s = 0.3;
    live.fly_mix();
    assert!(live.notice.is_none(), "{:?}", live.notice);
    let trim = live.main.trim().unwrap().to_vec();
    assert_eq!(live.mixer.flying_until_s(), Some(0.3));
    assert!(live.info.as_deref().unwrap().contains("mixer"));
    assert_eq!(live.t_s(), 0.0);
    // 50 ms in: the yaw rate is what the asked-for moment gives, r = N t / Izz.
    live.advance(0.05);
    let izz = live.vehicle().inertia_kg_m2.z;
    let r = live.state().rate_body_rad_s.z;
    let want = n_n_m * 0.05 / izz;
    assert!((r - want).abs() < 0.1 * want, "r {r} vs {want}");
    // The input ends at 0.3 s: the commands are the trim speeds again.
    for _ in 0..4 {
        live.advance(0.1);
    }
    assert!(live.t_s() > 0.3);
    assert_eq!(live.mixer.flying_until_s(), None);
    for (c, t) in live.config.rpm_commands().iter().zip(&trim) {
        assert!((c - t).abs() < 1e-9, "{c} vs {t}");
    }
    assert!(live
        .info
        .as_deref()
        .unwrap()
        .contains("back at the trim speeds"));
    // Reset in the middle of a flight gives the trim back too.
    live.fly_mix();
    live.advance(0.1);
    live.reset();
    assert_eq!(live.mixer.flying_until_s(), None);
    for (c, t) in live.config.rpm_commands().iter().zip(&trim) {
        assert!((c - t).abs() < 1e-9, "{c} vs {t}");
    }
}

#[test]
fn a_bad_mixer_duration_is_refused_by_name_and_nothing_flies() {
    let mut live = LiveSim::new(Preset::Normal);
    let before = live.config.clone();
    for bad in [f64::NAN, 0.0, -1.0, 60.0] {
        live.mixer.duration_s = bad;
        live.fly_mix();
        let notice = live.notice.take().unwrap();
        assert!(notice.contains("mixer.duration_s"), "{notice}");
        assert_eq!(live.mixer.flying_until_s(), None);
        assert_eq!(live.config, before);
    }
    // A request the core refuses (NaN) is said, not flown.
    live.mixer.duration_s = 0.5;
    live.mixer.moment_body_n_m = [f64::NAN, 0.0, 0.0];
    live.fly_mix();
    assert!(live.notice.take().unwrap().contains("mix.moment_n_m[0]"));
    assert!(live.mixer_state().is_none());
}

/// The 3D view's teaching layers: each motor's lift and sideways arrows add
/// up to its thrust arrow; the moment-part arrows along each body axis are
/// the parts scaled and add up to the total's arrow.
#[test]
fn the_3d_lift_split_and_moment_arrows_are_the_cores_parts() {
    use tiltlab::app::view::scene::SceneOptions;
    let mut live = LiveSim::new(Preset::VTail);
    live.trim();
    // A yaw pulse on the rear pair, one step in: the body moment is not zero.
    let trim = live.main.trim().unwrap().to_vec();
    let rpm: Vec<f64> = trim
        .iter()
        .zip([0.0, 300.0, 0.0, 0.0])
        .map(|(t, d)| t + d)
        .collect();
    live.config.set_rpm_commands(&rpm);
    live.set_config(live.config.clone()).unwrap();
    live.advance(0.0);
    live.step_once();
    let opts = SceneOptions {
        show_lift_split: true,
        show_moment_parts: true,
        ..SceneOptions::default()
    };
    let mesh = tiltlab::app::build_mesh(&live, &opts);
    let parts = live.main.moment_parts().unwrap();
    assert_eq!(mesh.lift_arrows.len(), 4);
    for (i, ((from, lift, tip), (t_from, t_to))) in
        mesh.lift_arrows.iter().zip(&mesh.thrust_arrows).enumerate()
    {
        assert!((*from - *t_from).length() < 1e-5, "motor {i}: start");
        assert!((*tip - *t_to).length() < 1e-4, "motor {i}: {tip} vs {t_to}");
        // The lift arrow points up (render +y) with the lift's length.
        let l = *lift - *from;
        let want = parts.thrust[i].lift_n as f32 * opts.thrust_scale_m_per_n;
        assert!(
            (l.y - want).abs() < 1e-5 && l.x.abs() < 1e-6 && l.z.abs() < 1e-6,
            "{l}"
        );
    }
    // The V-tail's rear motors lean: their sideways arrows are F sin(30 deg) long.
    let side = |i: usize| (mesh.lift_arrows[i].2 - mesh.lift_arrows[i].1).length();
    assert!(side(0) < 1e-5 && side(2) < 1e-5);
    let rear = parts.thrust[1].thrust_n as f32 * 0.5 * opts.thrust_scale_m_per_n;
    assert!((side(1) - rear).abs() < 1e-4, "{} vs {rear}", side(1));

    // Moment arrows: along yaw, the mechanisms' arrows add up to the total's.
    let len = |name: &str| {
        mesh.moment_arrows
            .iter()
            .find(|(n, _, _)| n == name)
            .map_or(0.0, |(_, a, b)| (*b - *a).length())
    };
    let total = len("yaw total");
    let scale = opts.moment_scale_m_per_n_m;
    assert!(
        (total - parts.total_n_m.z.abs() as f32 * scale).abs() < 1e-4,
        "{total}"
    );
    assert!(total > 0.01, "the pulse yaws: {total}");
    let lever: f64 = parts.per_motor.iter().map(|p| p.thrust_lever_n_m.z).sum();
    assert!((len("yaw thrust lever") - lever.abs() as f32 * scale).abs() < 1e-4);
    let labelled = mesh
        .labels
        .iter()
        .filter(|(_, t)| t.starts_with("yaw "))
        .count();
    assert!(labelled >= 2, "{:?}", mesh.labels);
}

/// The yaw ledger's text holds the core's numbers: each motor, the tilted
/// pair summed apart, and the total.
#[test]
fn the_yaw_ledger_text_lists_each_motor_and_the_tilted_pair() {
    use tiltlab::physics::moments::YawLedger;
    let live = LiveSim::new(Preset::VTail);
    let parts = live.main.moment_parts().unwrap();
    let ledger = YawLedger::new(live.vehicle(), &parts);
    let text = tiltlab::app::view::teach::yaw_ledger_text(&ledger);
    for row in [
        "M1 ",
        "M2 tilted",
        "M4 tilted",
        "tilted ",
        "upright",
        "total",
    ] {
        assert!(text.contains(row), "{row} in\n{text}");
    }
    let total_row = text.lines().last().unwrap();
    assert!(
        total_row.contains(&format!("{:+.4}", ledger.total_n_m)),
        "{total_row}"
    );
}

#[cfg(not(target_arch = "wasm32"))]
mod panels {
    use egui_kittest::kittest::Queryable;

    use crate::app_ui::harness;

    #[test]
    fn the_moment_parts_panel_takes_the_live_moment_apart() {
        let mut h = harness();
        h.step();
        h.get_by_label("Tilts and spins").click();
        h.step();
        h.get_by_label("Why it turns (moment parts)").click();
        h.step();
        h.step();
        // The V-tail at trim: each axis's total shown, with what makes it.
        for axis in ["roll", "pitch", "yaw"] {
            h.get_by_label_contains(&format!("{axis} total"));
        }
        assert!(h.query_all_by_label_contains("from:").count() == 3);
        // The tilt costs lift and power: the V-tail's rear motors are tilted.
        h.get_by_label_contains("does not lift");
        let power = h.get_by_label_contains("hover power");
        let text = format!("{power:?}");
        assert!(text.contains("untilted") && text.contains("W (+"), "{text}");
        // The numbers are the live ones: the totals equal the core's breakdown.
        let parts = h.state().live.main.moment_parts().unwrap().by_axis();
        h.get_by_label(&format!("yaw total {:+.4} N m", parts.yaw.total));
    }

    #[test]
    fn the_mixer_panel_shows_the_speeds_and_flies_them() {
        let mut h = harness();
        h.step();
        h.get_by_label("Tilts and spins").click();
        h.step();
        h.get_by_label("Mixer (moment to motor speeds)").click();
        h.step();
        h.state_mut().live.mixer.moment_body_n_m = [0.0, 0.0, 0.02];
        h.step();
        h.step();
        let s = h.state().live.mixer_state().unwrap();
        // Each motor's mixed speed is in the grid.
        for rpm in &s.rpm {
            assert!(h.query_all_by_label(&format!("{rpm:.0}")).count() >= 1);
        }
        h.get_by_label_contains("all of the request fits");
        h.get_by_label("Fly it from trim").click_accesskit();
        h.step();
        let live = &h.state().live;
        assert!(
            live.mixer.flying_until_s().is_some(),
            "{:?} {:?} t {}",
            live.notice,
            live.info,
            live.t_s()
        );
        h.get_by_label_contains("flying the mixed speeds until");
        // Far beyond the authority: said, with the motors at a limit.
        h.state_mut().live.mixer.moment_body_n_m = [0.0, 0.0, 3.0];
        h.step();
        h.step();
        h.get_by_label_contains("% is left over");
        assert!(h.query_all_by_label("at a limit").count() >= 1);
        h.get_by_label("Zero the request").click_accesskit();
        h.step();
        assert_eq!(h.state().live.mixer.moment_body_n_m, [0.0; 3]);
    }
}

//! `tiltlab analyse`: the paper's hexacopter (Du et al. 2015), the normal
//! quad, motors out, the JSON keys and bad input.

use super::{bin, stdout_ok, tmp};

fn analyse(args: &[&str]) -> serde_json::Value {
    serde_json::from_slice(&stdout_ok(bin().arg("analyse").args(args).arg("--json"))).unwrap()
}

fn normal_quad() -> std::path::PathBuf {
    let out = bin()
        .args(["scenario", "normal", "hover"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let file = tmp("normal-hover.toml");
    std::fs::write(&file, &out.stdout).unwrap();
    file
}

#[test]
fn the_papers_hexacopter_has_acai_1_4861_and_0_with_a_motor_out() {
    let a = analyse(&["scenarios/hexa_du2015.toml"]);
    assert!((a["acai"].as_f64().unwrap() - 1.4861).abs() < 1e-4, "{a}");
    assert_eq!(a["controllable"], true);
    assert_eq!(a["rank"], 4);
    // A symmetric hexa trims with six equal speeds.
    let rpm: Vec<f64> = a["trim_rpm"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(rpm.len(), 6);
    assert!(
        rpm.iter().all(|r| (r - rpm[0]).abs() < 1e-6 * rpm[0]),
        "{rpm:?}"
    );
    // Authority about every axis (the pseudo-inverse of a hexa's
    // effectiveness once lost yaw to nalgebra's non-square SVD).
    assert_eq!(a["uncontrollable"], serde_json::json!([]), "{a}");
    assert!(a["authority_n_m"]["yaw"].as_f64().unwrap() > 0.1, "{a}");
    // 36.75 N of thrust for 1.535 kg x 9.8.
    assert!((a["thrust_to_weight"].as_f64().unwrap() - 36.75 / (1.535 * 9.8)).abs() < 1e-12);
    for k in 1..=6 {
        let a = analyse(&["scenarios/hexa_du2015.toml", "--motor-out", &k.to_string()]);
        assert!(
            a["acai"].as_f64().unwrap().abs() < 1e-4,
            "motor {k} out: {a}"
        );
        assert_eq!(a["controllable"], false, "motor {k} out");
        assert_eq!(a["motors_out"], serde_json::json!([k]));
        // It still trims on the five (the hover point is on the boundary, not outside).
        assert_eq!(a["trim_rpm"][k - 1], 0.0, "{a}");
    }
}

#[test]
fn the_normal_quad_is_controllable_and_not_with_motor_1_out() {
    let file = normal_quad();
    let f = file.to_str().unwrap();
    let a = analyse(&[f]);
    assert!(a["acai"].as_f64().unwrap() > 0.0, "{a}");
    assert_eq!(a["controllable"], true);
    assert_eq!(a["rank"], 4);
    assert!(a["hover_power_w"].as_f64().unwrap() > 0.0);
    assert!(a["thrust_to_weight"].as_f64().unwrap() > 1.0);
    assert!(a["authority_n_m"]["yaw"].as_f64().unwrap() > 0.0);
    assert!(a["roll_pitch_slice_n_m"].as_array().unwrap().len() >= 4);
    let b = analyse(&[f, "--motor-out", "1"]);
    assert_eq!(b["controllable"], false, "{b}");
    assert!(b["acai"].as_f64().unwrap() <= 0.0);
    assert_eq!(b["rank"], 3);
    // No trim on three motors: an answer, with the residual.
    assert!(b["trim_rpm"].is_null());
    assert!(
        b["trim_error"].as_str().unwrap().contains("cannot cancel"),
        "{b}"
    );
    assert!(
        b["trim_residual_moment_n_m"].as_f64().unwrap() > 1e-3,
        "{b}"
    );
    assert!(b["hover_power_w"].is_null());
    // The quad's ACAI is bound by yaw toward zero thrust on two motors, so
    // 8000 rpm changes nothing; 6000 rpm (3.85 N a motor for 2.94 N at
    // hover) makes the upper limit bind and leaves less.
    let c = analyse(&[f, "--max-rpm", "8000"]);
    assert!((c["acai"].as_f64().unwrap() - a["acai"].as_f64().unwrap()).abs() < 1e-12);
    let c = analyse(&[f, "--max-rpm", "6000"]);
    assert!(
        c["acai"].as_f64().unwrap() < a["acai"].as_f64().unwrap(),
        "{c}"
    );
    // Human-readable.
    let out = bin()
        .arg("analyse")
        .arg(f)
        .args(["--motor-out", "1"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("ACAI") && text.contains("not controllable"),
        "{text}"
    );
}

#[test]
fn the_json_has_the_documented_keys() {
    let a = analyse(&[
        "scenarios/hexa_du2015.toml",
        "--motor-out",
        "2",
        "--motor-out",
        "5",
    ]);
    for key in [
        "acai",
        "controllable",
        "verdict",
        "rank",
        "trim_rpm",
        "trim_error",
        "trim_residual_force_n",
        "trim_residual_moment_n_m",
        "solved_tilt_deg",
        "authority_n_m",
        "weakest_direction",
        "hover_power_w",
        "thrust_to_weight",
        "motors_out",
        "roll_pitch_slice_n_m",
    ] {
        assert!(a.get(key).is_some(), "no `{key}` in {a}");
    }
    assert!(a["solved_tilt_deg"].is_null());
    assert_eq!(a["motors_out"], serde_json::json!([2, 5]));
}

#[test]
fn bad_input_is_an_error_naming_the_field() {
    let bad = tmp("bad-analyse.toml");
    std::fs::write(
        &bad,
        include_str!("../../scenarios/hexa_du2015.toml").replacen("ct = 0.1125", "ct = -1", 1),
    )
    .unwrap();
    let out = bin().arg("analyse").arg(&bad).output().unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad-analyse.toml") && err.contains("propeller.ct"),
        "{err}"
    );
    for (args, want) in [
        (vec!["--motor-out", "7"], "--motor-out"),
        (vec!["--motor-out", "0"], "--motor-out"),
        (vec!["--max-rpm=0"], "--max-rpm: must be a positive"),
    ] {
        let out = bin()
            .args(["analyse", "scenarios/hexa_du2015.toml"])
            .args(&args)
            .output()
            .unwrap();
        assert!(!out.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(want), "{args:?}: {err}");
    }
}

/// `tiltlab scenario KEY hover`, written to a file.
fn builtin(key: &str) -> std::path::PathBuf {
    let out = bin().args(["scenario", key, "hover"]).output().unwrap();
    assert!(
        out.status.success(),
        "{key}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let file = tmp(&format!("{key}-hover.toml"));
    std::fs::write(&file, &out.stdout).unwrap();
    file
}

#[test]
fn every_built_in_frame_trims_and_has_an_acai_and_the_tricopter_reports_its_tail() {
    for key in [
        "quad-plus",
        "hexa-x",
        "hexa-x-ppnnpn",
        "octo-x",
        "y6",
        "tricopter",
        "hexa-tilted",
        "quad-cg-aft",
    ] {
        let file = builtin(key);
        let a = analyse(&[file.to_str().unwrap()]);
        assert!(a["trim_rpm"].is_array(), "{key}: {a}");
        assert!(a["acai"].as_f64().unwrap().is_finite(), "{key}");
        assert!(a["thrust_to_weight"].as_f64().unwrap() > 2.0, "{key}: {a}");
        if key == "tricopter" {
            let tail = a["solved_tilt_deg"][1][0].as_f64().unwrap();
            assert!(tail.abs() > 0.5 && tail.abs() < 10.0, "{a}");
            assert!(
                a["solved_attitude_deg"][0].as_f64().unwrap().abs() > 0.1,
                "{a}"
            );
            assert!(a["verdict"].as_str().unwrap().contains("servo"), "{a}");
        } else {
            assert!(a["solved_tilt_deg"].is_null(), "{key}");
            assert_eq!(a["controllable"], true, "{key}: {a}");
        }
    }
    // Hexa X: no single motor may go (Du et al.); PPNNPN survives motor 1.
    let hexa = builtin("hexa-x");
    let a = analyse(&[hexa.to_str().unwrap(), "--motor-out", "1"]);
    assert_eq!(a["controllable"], false, "{a}");
    let pp = builtin("hexa-x-ppnnpn");
    let a = analyse(&[pp.to_str().unwrap(), "--motor-out", "1"]);
    assert_eq!(a["controllable"], true, "{a}");
    assert_eq!(a["trim_rpm"][0], 0.0, "{a}");
}

#[test]
fn the_paper_manoeuvres_are_refused_on_frames_without_the_paper_order() {
    let out = bin().args(["scenario", "hexa-x", "yaw"]).output().unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("yaw") && err.contains("hover or disturbance"),
        "{err}"
    );
    // The CG-aft quad keeps the paper's motor order: its pitch pulse means what it says.
    let out = bin()
        .args(["scenario", "quad-cg-aft", "pitch"])
        .output()
        .unwrap();
    assert!(out.status.success());
}

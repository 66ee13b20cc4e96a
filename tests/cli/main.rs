//! The `tiltlab` binary as a user runs it: CSV layout, determinism, errors.
//! (Built only with the `cli` feature: `required-features` in Cargo.toml.)
#![allow(clippy::unwrap_used)]

mod analyse;
mod ardupilot;

use std::path::PathBuf;
use std::process::Command;

mod lesson;
mod mix;
mod sweep;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_tiltlab"))
}

/// Runs `cmd`, fails the test with its stderr unless it succeeds, and gives its stdout.
fn stdout_ok(cmd: &mut Command) -> Vec<u8> {
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tiltlab-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn run_writes_the_documented_csv_and_is_bit_identical_twice() {
    let a = tmp("a.csv");
    let b = tmp("b.csv");
    for out in [&a, &b] {
        let st = bin()
            .args(["run", "scenarios/issue_example.toml", "--csv"])
            .arg(out)
            .status()
            .unwrap();
        assert!(st.success());
    }
    let text = std::fs::read_to_string(&a).unwrap();
    assert_eq!(
        text,
        std::fs::read_to_string(&b).unwrap(),
        "two runs differ"
    );
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        &header[..13],
        &["t", "x", "y", "z", "vx", "vy", "vz", "roll", "pitch", "yaw", "p", "q", "r"]
    );
    assert_eq!(
        &header[13..20],
        &[
            "m1_rpm",
            "m1_j",
            "m1_ct",
            "m1_cp",
            "m1_thrust",
            "m1_torque",
            "m1_v_axial"
        ]
    );
    assert_eq!(header.len(), 13 + 4 * 7);
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 2001);
    assert_eq!(rows[0][0], 0.0);
    assert_eq!(rows[2000][0], 2.0);
    // Thrust at t = 0 is CT rho n^2 D^4 of the constant propeller at 5800 rpm.
    let n: f64 = 5800.0 / 60.0;
    assert!((rows[0][17] - 0.115 * 1.225 * n * n * 0.2286f64.powi(4)).abs() < 1e-12);
}

#[test]
fn every_n_keeps_the_first_and_last_rows() {
    let out = tmp("every.csv");
    assert!(bin()
        .args([
            "run",
            "scenarios/issue_example.toml",
            "--every",
            "300",
            "--csv"
        ])
        .arg(&out)
        .status()
        .unwrap()
        .success());
    let text = std::fs::read_to_string(&out).unwrap();
    let t: Vec<&str> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(t.first(), Some(&"0"));
    assert_eq!(t.last(), Some(&"2"));
    assert_eq!(t.len(), 2000 / 300 + 2);
}

#[test]
fn errors_are_one_line_naming_file_and_key() {
    let bad = tmp("bad.toml");
    std::fs::write(
        &bad,
        include_str!("../../scenarios/issue_example.toml").replacen(
            "mass_kg = 1.5",
            "mass_kg = 0",
            1,
        ),
    )
    .unwrap();
    let out = bin()
        .args(["run"])
        .arg(&bad)
        .args(["--csv", "-"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(
        err.contains("bad.toml") && err.contains("vehicle.mass_kg"),
        "{err}"
    );
    let out = bin()
        .args(["run", "no/such/file.toml", "--csv", "-"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("no/such/file.toml"));
    let out = bin().args(["scenario", "hexa", "yaw"]).output().unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("hexa"));
}

#[test]
fn printed_builtin_scenarios_run() {
    let out = bin().args(["scenario", "vtail", "yaw"]).output().unwrap();
    assert!(out.status.success());
    let file = tmp("vtail-yaw.toml");
    std::fs::write(&file, &out.stdout).unwrap();
    let csv = tmp("vtail-yaw.csv");
    assert!(bin()
        .arg("run")
        .arg(&file)
        .arg("--csv")
        .arg(&csv)
        .status()
        .unwrap()
        .success());
}

#[test]
fn paper_json_reports_the_ratios() {
    let dir = tmp("paper");
    let out = bin()
        .args(["paper", "--json", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "yaw_rate_ratio_vtail_normal",
        "yaw_rate_ratio_dihedral_normal",
        "pitch_rate_ratio_vtail_normal",
        "pitch_rate_ratio_dihedral_normal",
        "roll_pitch_rate_ratio_vtail",
    ] {
        assert!(
            v[key].as_f64().is_some_and(|x| x.is_finite() && x > 0.0),
            "{key}: {}",
            v[key]
        );
    }
    for fig in 4..=9 {
        let found = std::fs::read_dir(&dir).unwrap().any(|e| {
            e.unwrap()
                .file_name()
                .to_string_lossy()
                .starts_with(&format!("fig{fig}_"))
        });
        assert!(found, "figure {fig} missing");
    }
    assert!(dir.join("vtail-yaw.csv").exists());
}

#[test]
fn sweep_json_has_the_documented_keys() {
    let out = bin()
        .args([
            "sweep",
            "--preset",
            "vtail",
            "--tilt-deg",
            "0:45:15",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 4);
    for r in rows {
        for k in [
            "tilt_deg",
            "yaw_authority_n_m",
            "pitch_authority_n_m",
            "roll_authority_n_m",
            "hover_power_w",
        ] {
            assert!(r[k].as_f64().is_some(), "{k} in {r}");
        }
    }
    let out = bin()
        .args(["sweep", "--preset", "vtail", "--tilt-deg", "45:0:1"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--tilt-deg"));
}

#[test]
fn replay_json_reports_zero_divergence_for_the_shipped_exact_log() {
    let svg = tmp("replay.svg");
    let csv = tmp("replay.csv");
    let out = bin()
        .args([
            "replay",
            "assets/validation/log_exact.csv",
            "--scenario",
            "assets/validation/vtail.toml",
            "--calibration",
            "assets/validation/bench.csv",
            "--json",
            "--svg",
        ])
        .arg(&svg)
        .arg("--csv")
        .arg(&csv)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for k in [
        "max_divergence_roll_rad",
        "max_divergence_pitch_rad",
        "max_divergence_yaw_rad",
    ] {
        assert!(v[k].as_f64().unwrap() < 1e-9, "{k}: {v}");
    }
    assert!(std::fs::read_to_string(&svg).unwrap().contains("measured"));
    let rows = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(rows.lines().count(), 602, "header + 601 rows");
    // The mismatched log with the paper-style corrections given on the command line.
    let out = bin()
        .args([
            "replay",
            "assets/validation/log_mismatch.csv",
            "--scenario",
            "assets/validation/vtail.toml",
            "--calibration",
            "assets/validation/bench.csv",
            "--motor-rpm-scale",
            "1,1.045,1,1",
            "--arm-delta-mm",
            "3,3,3,3",
            "--json",
        ])
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["max_divergence_roll_rad"].as_f64().unwrap() < 1e-9, "{v}");
    // A bad option value names the option.
    let out = bin()
        .args([
            "replay",
            "assets/validation/log_exact.csv",
            "--scenario",
            "assets/validation/vtail.toml",
            "--calibration",
            "assets/validation/bench.csv",
            "--motor-rpm-scale",
            "1,2",
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--motor-rpm-scale: needs one value per motor (4), got 2"),
        "{err}"
    );
}

#[test]
fn longrun_under_the_controller_completes_every_preset() {
    let out = bin()
        .args(["longrun", "--controller", "--hours", "0.01", "--json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for r in v.as_array().unwrap() {
        assert!(r["stopped"].is_null(), "{r}");
        assert_eq!(r["controlled"], true);
        assert!(r["max_lean_rad"].as_f64().unwrap() < 0.02, "{r}");
    }
}

#[test]
fn a_controlled_scenario_is_bit_identical_twice() {
    let a = tmp("ctl_a.csv");
    let b = tmp("ctl_b.csv");
    for out in [&a, &b] {
        let st = bin()
            .args([
                "run",
                "scenarios/vtail_controlled.toml",
                "--every",
                "10",
                "--csv",
            ])
            .arg(out)
            .status()
            .unwrap();
        assert!(st.success());
    }
    let text = std::fs::read_to_string(&a).unwrap();
    assert!(
        text == std::fs::read_to_string(&b).unwrap(),
        "two controlled runs differ"
    );
    assert_eq!(
        text.lines().count(),
        1 + 801,
        "header + 8 s at every 10th step"
    );
}

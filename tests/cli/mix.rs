//! `tiltlab mix`: the documented JSON keys, what the numbers mean, and
//! errors that name the flag or the reason.

use super::{bin, tmp};

fn mix_json(args: &[&str]) -> serde_json::Value {
    let out = bin().arg("mix").args(args).arg("--json").output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn numbers(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn mix_json_has_the_documented_keys_and_meets_a_small_request() {
    let v = mix_json(&["scenarios/vtail_controlled.toml", "--moment", "0,0,0.01"]);
    for key in [
        "rpm",
        "moment_n_m",
        "saturated",
        "fraction",
        "trim_rpm",
        "thrust_n",
        "wanted_thrust_n",
        "fitted_rpm",
        "force_body_n",
        "requested_moment_n_m",
        "requested_thrust_n",
        "uncontrollable",
    ] {
        assert!(v.get(key).is_some(), "missing {key}: {v}");
    }
    assert_eq!(numbers(&v["rpm"]).len(), 4);
    assert_eq!(v["saturated"].as_array().unwrap().len(), 4);
    assert!(v["saturated"]
        .as_array()
        .unwrap()
        .iter()
        .all(|s| s == false));
    assert_eq!(v["fraction"].as_f64().unwrap(), 1.0);
    let m = numbers(&v["moment_n_m"]);
    assert!(
        (m[2] - 0.01).abs() < 5e-4 && m[0].abs() < 5e-4 && m[1].abs() < 5e-4,
        "{m:?}"
    );
    // The V-tail's yaw comes mostly from the rear pair: raising M2 and
    // lowering M4 about trim (their side forces yaw the same way).
    let rpm = numbers(&v["rpm"]);
    let trim = numbers(&v["trim_rpm"]);
    assert!(
        rpm[1] < trim[1] && rpm[3] > trim[3],
        "{rpm:?} about {trim:?}"
    );
    // Default thrust: the hover thrust m g (1.2 kg x 9.81).
    assert!((v["requested_thrust_n"].as_f64().unwrap() - 1.2 * 9.81).abs() < 1e-12);
}

#[test]
fn mix_saturates_a_huge_request_and_takes_thrust_and_max_rpm() {
    let v = mix_json(&[
        "scenarios/issue_example.toml",
        "--moment",
        "-0.5,0.2,3",
        "--thrust",
        "16",
        "--max-rpm",
        "9000",
    ]);
    let f = v["fraction"].as_f64().unwrap();
    assert!(f > 0.0 && f < 1.0, "{f}");
    assert!(v["saturated"].as_array().unwrap().iter().any(|s| s == true));
    assert!(numbers(&v["rpm"])
        .iter()
        .all(|r| (0.0..=9000.0).contains(r)));
    assert_eq!(v["requested_thrust_n"].as_f64().unwrap(), 16.0);
    // The table form says the same in words.
    let out = bin()
        .args(["mix", "scenarios/issue_example.toml", "--moment=-0.5,0.2,3"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("saturated") && text.contains("fraction of the request"),
        "{text}"
    );
}

#[test]
fn mix_errors_name_the_flag_or_the_reason() {
    for bad in ["1,2", "1,2,3,4", "nan,0,0", "a,b,c", ""] {
        let out = bin()
            .args(["mix", "scenarios/issue_example.toml", "--moment", bad])
            .output()
            .unwrap();
        assert!(!out.status.success(), "{bad}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert!(err.contains("--moment"), "{bad}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
    let out = bin()
        .args([
            "mix",
            "scenarios/issue_example.toml",
            "--moment",
            "0,0,0",
            "--max-rpm",
            "3000",
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8(out.stderr).unwrap().contains("--max-rpm"));
    // A vehicle whose spins cannot cancel the drag torques has no trim.
    let text = std::fs::read_to_string("scenarios/issue_example.toml")
        .unwrap()
        .replace("spin = \"ccw\"", "spin = \"cw\"");
    let path = tmp("all_cw.toml");
    std::fs::write(&path, text).unwrap();
    let out = bin()
        .arg("mix")
        .arg(&path)
        .args(["--moment", "0,0,0"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("does not trim") && err.contains("all_cw.toml"),
        "{err}"
    );
}

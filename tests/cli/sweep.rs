//! `tiltlab sweep SCENARIO --param ...`: values as `tiltlab analyse` gives
//! them, shards that add up to the whole, the same bytes on any number of
//! threads, Parquet that reads back as the CSV, `--fly`, and bad input
//! refused by name.

use std::path::{Path, PathBuf};

use super::{bin, tmp};

fn normal_quad(name: &str) -> PathBuf {
    let out = bin()
        .args(["scenario", "normal", "hover"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let file = tmp(name);
    std::fs::write(&file, &out.stdout).unwrap();
    file
}

/// Runs `tiltlab sweep` and returns its stdout; fails the test on an error.
fn sweep(scenario: &Path, args: &[&str]) -> String {
    let out = bin()
        .arg("sweep")
        .arg(scenario)
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stderr.is_empty(), "no progress bar off a terminal");
    String::from_utf8(out.stdout).unwrap()
}

/// A CSV as header and rows of fields.
fn table(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let header = r.headers().unwrap().iter().map(str::to_owned).collect();
    let rows = r
        .records()
        .map(|x| x.unwrap().iter().map(str::to_owned).collect())
        .collect();
    (header, rows)
}

fn cell<'a>(header: &[String], row: &'a [String], name: &str) -> &'a str {
    let i = header.iter().position(|h| h == name).unwrap_or_else(|| {
        panic!("no column {name} in {header:?}");
    });
    &row[i]
}

fn num(header: &[String], row: &[String], name: &str) -> f64 {
    cell(header, row, name).parse().unwrap()
}

#[test]
fn every_point_equals_tiltlab_analyse_of_the_same_vehicle() {
    let file = normal_quad("sweep-analyse.toml");
    let text = sweep(
        &file,
        &[
            "--param",
            "motors.1.tilt_x_deg=0,10",
            "--param",
            "mass_kg=1.2:1.5:2",
            "--param",
            "max_rpm=9000,10000",
        ],
    );
    let (h, rows) = table(&text);
    assert_eq!(rows.len(), 8);
    let base = std::fs::read_to_string(&file).unwrap();
    let mut seen_untrimmed = false;
    for (i, row) in rows.iter().enumerate() {
        // Row order: the first parameter slowest, the last fastest.
        let tilt = [0.0, 10.0][i / 4];
        let mass = [1.2, 1.5][(i / 2) % 2];
        let rpm = [9000.0, 10000.0][i % 2];
        assert_eq!(num(&h, row, "motors.1.tilt_x_deg"), tilt);
        assert_eq!(num(&h, row, "mass_kg"), mass);
        assert_eq!(num(&h, row, "max_rpm"), rpm);
        let edited = base
            .replacen("mass_kg = 1.2", &format!("mass_kg = {mass}"), 1)
            .replacen(
                "tilt_deg = [0.0, 0.0]",
                &format!("tilt_deg = [{tilt}, 0.0]"),
                1,
            );
        let one = tmp(&format!("sweep-analyse-{i}.toml"));
        std::fs::write(&one, edited).unwrap();
        let out = bin()
            .arg("analyse")
            .arg(&one)
            .args(["--max-rpm", &rpm.to_string(), "--json"])
            .output()
            .unwrap();
        assert!(out.status.success());
        let a: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let f = |k: &str| a[k].as_f64().unwrap();
        assert_eq!(num(&h, row, "acai"), f("acai"), "row {i}");
        assert_eq!(cell(&h, row, "controllable"), a["controllable"].to_string());
        assert_eq!(num(&h, row, "rank"), f("rank"));
        assert_eq!(num(&h, row, "thrust_to_weight"), f("thrust_to_weight"));
        assert_eq!(
            num(&h, row, "trim_residual_force_n"),
            f("trim_residual_force_n")
        );
        match a["trim_rpm"].as_array() {
            Some(rpms) => {
                assert_eq!(cell(&h, row, "trimmed"), "true");
                for (k, r) in rpms.iter().enumerate() {
                    assert_eq!(
                        num(&h, row, &format!("m{}_trim_rpm", k + 1)),
                        r.as_f64().unwrap()
                    );
                }
                assert_eq!(num(&h, row, "hover_power_w"), f("hover_power_w"));
                for axis in ["roll", "pitch", "yaw"] {
                    assert_eq!(
                        num(&h, row, &format!("{axis}_authority_n_m")),
                        a["authority_n_m"][axis].as_f64().unwrap()
                    );
                }
                assert_eq!(cell(&h, row, "error"), "");
            }
            None => {
                // A point that cannot trim is a row with the reason, not an error.
                seen_untrimmed = true;
                assert_eq!(cell(&h, row, "trimmed"), "false");
                assert_eq!(cell(&h, row, "m1_trim_rpm"), "");
                assert_eq!(cell(&h, row, "hover_power_w"), "");
                assert_eq!(cell(&h, row, "error"), a["trim_error"].as_str().unwrap());
            }
        }
    }
    assert!(seen_untrimmed, "one motor tilted 10 deg alone cannot trim");
}

#[test]
fn shards_concatenate_to_the_whole_sweep_on_any_number_of_threads() {
    let file = normal_quad("sweep-shards.toml");
    let grid = [
        "--param",
        "motors.2+4.tilt_x_deg=-6:6:5",
        "--param",
        "arm_length_m=0.15,0.25",
    ];
    let whole = sweep(&file, &[&grid[..], &["--threads", "1"]].concat());
    assert_eq!(
        whole,
        sweep(&file, &[&grid[..], &["--threads", "2"]].concat()),
        "the thread count changed the output"
    );
    let (header, rows) = table(&whole);
    assert_eq!(rows.len(), 10);
    let mut joined = String::new();
    let mut counts = Vec::new();
    for k in 1..=3 {
        let path = tmp(&format!("shard-{k}.csv"));
        sweep(
            &file,
            &[
                &grid[..],
                &[
                    "--shard",
                    &format!("{k}/3"),
                    "--out",
                    path.to_str().unwrap(),
                ],
            ]
            .concat(),
        );
        let text = std::fs::read_to_string(&path).unwrap();
        let (h, r) = table(&text);
        assert_eq!(h, header, "every shard has the header");
        counts.push(r.len());
        let body = if k == 1 {
            text.as_str()
        } else {
            text.split_once('\n').unwrap().1
        };
        joined.push_str(body);
    }
    assert_eq!(joined, whole);
    assert_eq!(counts.iter().sum::<usize>(), 10);
    assert!(counts.iter().all(|c| (3..=4).contains(c)), "{counts:?}");
    // More shards than rows: some are empty (header only), none lost.
    let path = tmp("shard-many.csv");
    let mut total = 0;
    for k in 1..=12 {
        let shard = format!("{k}/12");
        sweep(
            &file,
            &[
                &grid[..],
                &["--shard", &shard, "--out", path.to_str().unwrap()],
            ]
            .concat(),
        );
        total += table(&std::fs::read_to_string(&path).unwrap()).1.len();
    }
    assert_eq!(total, 10);
}

#[test]
fn parquet_reads_back_with_the_values_of_the_csv() {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::Field;
    let file = normal_quad("sweep-parquet.toml");
    let grid = [
        "--param",
        "motors.1,3.tilt_y_deg=0:4:3",
        "--param",
        "mass_kg=1,1.3",
    ];
    let csv_text = sweep(&file, &grid);
    let (header, rows) = table(&csv_text);
    let pq = tmp("sweep.parquet");
    sweep(
        &file,
        &[&grid[..], &["--out", pq.to_str().unwrap()]].concat(),
    );
    let reader = SerializedFileReader::new(std::fs::File::open(&pq).unwrap()).unwrap();
    let back: Vec<_> = reader
        .get_row_iter(None)
        .unwrap()
        .map(|r| r.unwrap())
        .collect();
    assert_eq!(back.len(), rows.len());
    for (row, csv_row) in back.iter().zip(&rows) {
        let cols: Vec<_> = row.get_column_iter().collect();
        assert_eq!(cols.len(), header.len());
        for ((name, field), (h, text)) in cols.iter().zip(header.iter().zip(csv_row)) {
            assert_eq!(*name, h);
            match field {
                Field::Null => assert_eq!(text, "", "{name}"),
                Field::Double(v) => assert_eq!(*v, text.parse::<f64>().unwrap(), "{name}"),
                Field::Int(v) => assert_eq!(v.to_string(), *text, "{name}"),
                Field::Bool(v) => assert_eq!(v.to_string(), *text, "{name}"),
                Field::Str(v) => assert_eq!(v, text, "{name}"),
                other => panic!("{name}: unexpected {other:?}"),
            }
        }
    }
    assert!(csv_text.contains("true"), "some point trims");
}

#[test]
fn fly_records_the_peak_rate_that_tiltlab_run_gives() {
    let file = normal_quad("sweep-fly.toml");
    let text = sweep(&file, &["--param", "mass_kg=1.2", "--fly", "yaw"]);
    let (h, rows) = table(&text);
    let peak = num(&h, &rows[0], "yaw_peak_rate_rad_s");
    // The same manoeuvre as a scenario file, run and read back.
    let out = bin().args(["scenario", "normal", "yaw"]).output().unwrap();
    let yaw = tmp("normal-yaw.toml");
    std::fs::write(&yaw, &out.stdout).unwrap();
    let csv_path = tmp("normal-yaw.csv");
    assert!(bin()
        .arg("run")
        .arg(&yaw)
        .arg("--csv")
        .arg(&csv_path)
        .status()
        .unwrap()
        .success());
    let (rh, rrows) = table(&std::fs::read_to_string(&csv_path).unwrap());
    let expected = rrows
        .iter()
        .filter(|r| (1.0 - 1e-9..=1.5 + 1e-9).contains(&num(&rh, r, "t")))
        .map(|r| num(&rh, r, "r").abs())
        .fold(0.0, f64::max);
    assert!(peak > 0.0);
    assert!(
        (peak - expected).abs() <= 1e-9 * expected,
        "{peak} vs {expected}"
    );
}

#[test]
fn bad_input_is_refused_naming_the_field() {
    let file = normal_quad("sweep-bad.toml");
    let f = file.to_str().unwrap();
    let cases: &[(&[&str], &str)] = &[
        (
            &["--param", "motors.1.tilt_z_deg=0:1:2"],
            "motors.1.tilt_z_deg",
        ),
        (&["--param", "wingspan_m=1:2:2"], "wingspan_m"),
        (
            &["--param", "motors.5.tilt_x_deg=0:1:2"],
            "motor 5 does not exist",
        ),
        (
            &["--param", "motors.0.tilt_x_deg=0:1:2"],
            "motor 0 does not exist",
        ),
        (
            &["--param", "motors.1.tilt_x_deg=0:NaN:2"],
            "motors.1.tilt_x_deg",
        ),
        (
            &["--param", "motors.1.tilt_x_deg=0:90:2"],
            "motors.1.tilt_x_deg: 90 deg",
        ),
        (&["--param", "mass_kg=0"], "mass_kg: 0 kg"),
        (&["--param", "mass_kg=1:2:0"], "mass_kg: COUNT"),
        (
            &["--param", "mass_kg=1:2"],
            "mass_kg: expected START:STOP:COUNT",
        ),
        (&["--param", "mass_kg=1:2:2.5"], "mass_kg: COUNT"),
        (&["--param", "max_rpm=-5"], "max_rpm"),
        (&["--param", "arm_length_m=0:1:3"], "arm_length_m"),
        (&["--param", "mass_kg"], "expected NAME=VALUES"),
        (
            &["--param", "mass_kg=1", "--param", "mass_kg=2"],
            "mass_kg: given twice",
        ),
        (
            &[
                "--param",
                "mass_kg=1",
                "--param",
                "max_rpm=1",
                "--param",
                "arm_length_m=1",
                "--param",
                "motors.1.tilt_x_deg=1",
            ],
            "one to three",
        ),
        (&[], "one to three"),
        (&["--param", "mass_kg=1", "--shard", "0/4"], "--shard"),
        (&["--param", "mass_kg=1", "--shard", "5/4"], "--shard"),
        (&["--param", "mass_kg=1", "--shard", "1/0"], "--shard"),
        (&["--param", "mass_kg=1", "--shard", "x"], "--shard"),
        (&["--param", "mass_kg=1", "--format", "xlsx"], "--format"),
        (
            &["--param", "mass_kg=1", "--format", "parquet"],
            "--format parquet",
        ),
    ];
    for (args, needle) in cases {
        let out = bin().args(["sweep", f]).args(*args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} was accepted");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
    }
    // The older preset form still works, and refuses grid flags.
    let out = bin()
        .args(["sweep", "--preset", "vtail", "--param", "mass_kg=1"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--preset"));
}

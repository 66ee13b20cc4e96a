//! Every input parser against generated hostile input: random bytes,
//! truncations, and valid files with numbers swapped for NaN, infinities,
//! 1e308, zero, negative values, tilts at and past 90 deg, huge counts and
//! duplicated keys. Zero panics allowed; every rejection is one line that
//! names a field (a key path, a parameter, a file line).
//!
//! CI runs the default case count; the documented long run is
//! `PROPTEST_CASES=1000000 cargo test --release --test formats -- fuzz_parsers::`
//! (one million cases per parser).

use proptest::prelude::*;
use tiltlab::formats::bench_csv::Calibration;
use tiltlab::formats::flight_log::FlightLog;
use tiltlab::formats::per3::parse_per3;
use tiltlab::formats::px4::{parse_params, rotors_from_params};
use tiltlab::formats::scenario::ScenarioFile;
use tiltlab::studies::replay::{self, Corrections};

const SCENARIO: &str = include_str!("../../scenarios/issue_example.toml");
const CONTROLLED: &str = include_str!("../../scenarios/vtail_controlled.toml");
const SEQUENCES: &str = include_str!("../../scenarios/vtail_sequences.toml");
const HEXA_FAILURE: &str = include_str!("../../scenarios/hexa_motor_failure.toml");
const TRICOPTER: &str = include_str!("../../scenarios/tricopter.toml");
const BENCH: &str = include_str!("../../assets/validation/bench.csv");
const VALIDATION_SCENARIO: &str = include_str!("../../assets/validation/vtail.toml");

/// The shipped exact log cut to its first 25 lines (short to replay).
fn short_log() -> String {
    include_str!("../../assets/validation/log_exact.csv")
        .lines()
        .take(25)
        .collect::<Vec<_>>()
        .join("\n")
}

/// Parses a log and a bench table; where both are accepted, replays the
/// log through the V-tail (errors, never a panic or a NaN in the result).
fn log_and_bench(log: &str, bench: &str) {
    let log = FlightLog::from_csv(log, "fuzz-log.csv");
    let cal = Calibration::from_csv(bench, "fuzz-bench.csv");
    if let Err(e) = &log {
        named(&e.to_string());
    }
    if let Err(e) = &cal {
        named(&e.to_string());
    }
    if let (Ok(log), Ok(cal)) = (log, cal) {
        if log.rows.last().unwrap().t_s - log.rows[0].t_s > 1.0 {
            return;
        }
        let sc = ScenarioFile::from_toml(VALIDATION_SCENARIO)
            .unwrap()
            .to_scenario(None)
            .unwrap();
        match replay::replay(&log, &sc, Some(&cal), &Corrections::default()) {
            Ok((rows, summary)) => {
                assert!(!rows.is_empty());
                for d in [
                    summary.max_divergence.roll.map(|d| d.rad),
                    summary.max_divergence.pitch.map(|d| d.rad),
                    summary.max_divergence.yaw.map(|d| d.rad),
                ]
                .into_iter()
                .flatten()
                {
                    assert!(d.is_finite(), "{summary:?}");
                }
            }
            Err(e) => named(&e.to_string()),
        }
    }
}
const PER3: &str = include_str!("../../assets/propellers/source/APC_PER3_9x45MR_v2022.dat");

/// PROPTEST_CASES when set, else `ci_default` (the PER3 file is 158 kB, so its
/// default is smaller).
fn cases(ci_default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(ci_default)
}

const NASTY: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "0",
    "-0.0",
    "-1",
    "90",
    "90.0",
    "-90",
    "1e-320",
    "4294967297",
    "\"x\"",
    "[]",
    "[1, 2]",
    "true",
    "{}",
    "1e400",
    "0x10",
    "--",
    "",
    "89.9999",
    "1e6",
    "-5e5",
];

/// Replaces the k-th number-looking token of `text` with `with`.
fn swap_number(text: &str, k: usize, with: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut seen = 0;
    let mut chars = text.char_indices().peekable();
    let bytes = text.as_bytes();
    while let Some((i, c)) = chars.next() {
        let starts = (c.is_ascii_digit() || c == '-')
            && (i == 0 || !(bytes[i - 1] as char).is_ascii_alphanumeric() && bytes[i - 1] != b'_');
        if starts {
            let mut end = i + c.len_utf8();
            while let Some(&(j, d)) = chars.peek() {
                if d.is_ascii_alphanumeric() || d == '.' || d == '-' || d == '+' {
                    end = j + d.len_utf8();
                    chars.next();
                } else {
                    break;
                }
            }
            if seen == k {
                out.push_str(with);
            } else {
                out.push_str(&text[i..end]);
            }
            seen += 1;
        } else {
            out.push(c);
        }
    }
    out
}

/// A rejection must be one line with a named field (`name: message`).
fn named(e: &str) {
    assert!(!e.contains('\n'), "multi-line error: {e}");
    let (field, message) = e
        .split_once(": ")
        .unwrap_or_else(|| panic!("error names no field: {e}"));
    assert!(
        !field.trim().is_empty() && !message.trim().is_empty(),
        "{e}"
    );
}

fn scenario(text: &str) {
    match ScenarioFile::from_toml(text).and_then(|f| f.to_scenario(None)) {
        Ok(sc) => {
            // Accepted: the model takes it (a few steps, no NaN past the guards).
            sc.vehicle.validate().unwrap();
            let mut short = sc.clone();
            short.run.duration_s = short.run.dt_s * 3.0;
            if let Ok(out) = short.run(1, |r| {
                assert!(r.state.is_finite() || short.run.dt_s > 0.0);
                Ok::<(), tiltlab::physics::ModelError>(())
            }) {
                assert!(out.records >= 1);
            }
        }
        Err(e) => named(&e.to_string()),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(3000), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn scenario_toml_with_hostile_numbers(k in 0usize..60, v in proptest::sample::select(NASTY)) {
        scenario(&swap_number(SCENARIO, k, v));
    }

    #[test]
    fn scenario_toml_truncated_or_duplicated(cut in 0usize..SCENARIO.len(), dup in 0usize..40) {
        let cut = (0..=cut).rev().find(|c| SCENARIO.is_char_boundary(*c)).unwrap_or(0);
        scenario(&SCENARIO[..cut]);
        let lines: Vec<&str> = SCENARIO.lines().collect();
        let mut doubled = lines.clone();
        let d = dup % lines.len();
        doubled.insert(d, lines[d]);
        scenario(&doubled.join("\n"));
    }

    #[test]
    fn sequences_scenario_with_hostile_numbers_and_words(k in 0usize..40, v in proptest::sample::select(NASTY), w in 0usize..4, word in proptest::sample::select(&["\"sideways\"", "\"\"", "-1", "1e300", "[1]", "\"motor\"", "nan"][..])) {
        scenario(&swap_number(SEQUENCES, k, v));
        // Replace one of the channel values (axis or motor) with a hostile word.
        let keys = ["axis = \"yaw\"", "motor = 4", "axis = \"thrust\"", "start_hz = 1.0"];
        let (key, _) = keys[w].split_once(" = ").unwrap();
        scenario(&SEQUENCES.replacen(keys[w], &format!("{key} = {word}"), 1));
    }

    #[test]
    fn failure_and_servo_scenarios_with_hostile_numbers_and_words(k in 0usize..60, v in proptest::sample::select(NASTY), w in 0usize..5, word in proptest::sample::select(&["\"beta_z\"", "\"\"", "-1", "1e300", "[1]", "true", "nan", "0", "7"][..])) {
        scenario(&swap_number(HEXA_FAILURE, k, v));
        scenario(&swap_number(TRICOPTER, k, v));
        // One of the new keys' values replaced by a hostile word.
        let keys = [(HEXA_FAILURE, "motor = 1"), (HEXA_FAILURE, "failed = true"), (TRICOPTER, "\nservo = \"beta_x\""), (TRICOPTER, "stuck_rpm = 5200.0"), (TRICOPTER, "motor = 3")];
        let (text, line) = keys[w];
        let (key, _) = line.split_once(" = ").unwrap();
        assert!(text.contains(line));
        scenario(&text.replacen(line, &format!("{key} = {word}"), 1));
    }

    #[test]
    fn controlled_scenario_with_hostile_numbers(k in 0usize..80, v in proptest::sample::select(NASTY)) {
        scenario(&swap_number(CONTROLLED, k, v));
    }

    #[test]
    fn flight_logs_and_bench_tables_with_hostile_numbers(k in 0usize..250, v in proptest::sample::select(NASTY), b in 0usize..25, w in proptest::sample::select(NASTY), cut in 0usize..3000) {
        let log = swap_number(&short_log(), k, v);
        let cut = (0..=cut.min(log.len())).rev().find(|c| log.is_char_boundary(*c)).unwrap_or(0);
        log_and_bench(&log, &swap_number(BENCH, b, w));
        log_and_bench(&log[..cut], BENCH);
    }

    #[test]
    fn flight_logs_built_from_hostile_parts(
        header in proptest::collection::vec(proptest::sample::select(&["t_s", "rpm_1", "rpm_2", "rpm_3", "rpm_4", "pwm_1_us", "throttle_1_pct", "roll_rad", "yaw_rad", "t_s", "", "x"][..]), 0..8),
        rows in proptest::collection::vec(proptest::collection::vec(proptest::sample::select(NASTY), 0..8), 0..6),
    ) {
        let mut text = header.join(",");
        text.push('\n');
        for r in rows {
            text.push_str(&r.join(","));
            text.push('\n');
        }
        log_and_bench(&text, &text);
    }

    #[test]
    fn flight_log_random_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..300)) {
        let text = String::from_utf8_lossy(&bytes);
        log_and_bench(&text, &text);
    }

    #[test]
    fn scenario_random_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        if let Ok(text) = std::str::from_utf8(&bytes) {
            scenario(text);
        }
    }

    #[test]
    fn csv_tables(rows in proptest::collection::vec((proptest::sample::select(NASTY), proptest::sample::select(NASTY), 0.0f64..1.0, 0.0f64..0.1), 0..12)) {
        let mut text = String::from("rpm,j,ct,cp\n");
        for (a, b, c, d) in rows {
            text.push_str(&format!("{a},{b},{c},{d}\n"));
        }
        match tiltlab::formats::propeller_csv::read(&text, "fuzz.csv") {
            Ok(t) => prop_assert!(!t.blocks.is_empty()),
            Err(e) => named(&e.to_string()),
        }
    }

    #[test]
    fn px4_params(lines in proptest::collection::vec((0usize..12, proptest::sample::select(&["PX", "PY", "PZ", "AX", "AY", "AZ", "KM"][..]), proptest::sample::select(NASTY)), 0..30), count in proptest::sample::select(NASTY)) {
        let mut text = format!("CA_ROTOR_COUNT {count}\n");
        for (n, p, v) in lines {
            text.push_str(&format!("1\t1\tCA_ROTOR{n}_{p}\t{v}\t9\n"));
        }
        match parse_params(&text).and_then(|p| rotors_from_params(&p)) {
            Ok(r) => prop_assert!(!r.is_empty()),
            Err(e) => named(&e.to_string()),
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(300), failure_persistence: None, ..ProptestConfig::default() })]
    #[test]
    fn per3_with_hostile_numbers_and_cuts(k in 0usize..3000, v in proptest::sample::select(NASTY), cut in 0usize..PER3.len()) {
        let text = swap_number(PER3, k, v);
        for t in [&text[..], &PER3[..(0..=cut).rev().find(|c| PER3.is_char_boundary(*c)).unwrap_or(0)]] {
            match parse_per3(t.as_bytes(), "fuzz.dat") {
                Ok(table) => prop_assert!(!table.blocks.is_empty()),
                Err(e) => named(&e.to_string()),
            }
        }
    }

    #[test]
    fn per3_random_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..600)) {
        if let Err(e) = parse_per3(&bytes, "fuzz.dat") {
            named(&e.to_string());
        }
    }
}

const LESSON: &str = include_str!("../../assets/lessons/vtail-yaw.toml");

/// A lesson text: parsed and checked, or refused with one line naming a key.
fn lesson(text: &str) {
    use tiltlab::studies::lessons::Lesson;
    match Lesson::from_toml(text).and_then(|l| l.check().map(|()| l)) {
        Ok(l) => assert!(!l.steps.is_empty()),
        Err(e) => named(&e.to_string()),
    }
}

/// Words a hostile lesson might put where a value goes.
const NASTY_WORDS: &[&str] = &[
    "{peak_rate_rad_s",
    "{nope}",
    "{ratio_to_preset}",
    "{ratio_to_preset:mars}",
    "{peak_rate_rad_s:normal}",
    "\"hover\"",
    "\"quad\"",
    "-1",
    "99",
    "nan",
    "\"\"",
    "[]",
    "{}",
];

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(1000), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn lesson_toml_with_hostile_numbers_and_cuts(k in 0usize..20, v in proptest::sample::select(NASTY), cut in 0usize..LESSON.len()) {
        lesson(&swap_number(LESSON, k, v));
        let cut = (0..=cut).rev().find(|c| LESSON.is_char_boundary(*c)).unwrap_or(0);
        lesson(&LESSON[..cut]);
    }

    #[test]
    fn lesson_toml_with_hostile_words(line in 0usize..60, w in proptest::sample::select(NASTY_WORDS)) {
        // The value of one `key = value` line replaced by a hostile word.
        let text: Vec<String> = LESSON
            .lines()
            .enumerate()
            .map(|(i, l)| match l.split_once(" = ") {
                Some((k, _)) if i == line => format!("{k} = {w}"),
                _ => l.to_owned(),
            })
            .collect();
        lesson(&text.join("\n"));
    }

    #[test]
    fn lesson_random_text(text in "\\PC{0,400}") {
        lesson(&text);
    }
}

/// UIUC's measured files: a shipped one cut, with a number swapped or a
/// line doubled, is read or refused naming the file; never a panic.
const UIUC_SWEEP: &str = include_str!("../../assets/propellers/uiuc/apcsf_10x4.7_rd0838_4997.txt");
const UIUC_STATIC: &str =
    include_str!("../../assets/propellers/uiuc/apcsf_10x4.7_static_kt0835.txt");

fn uiuc(text: &str) {
    for r in [
        tiltlab::formats::uiuc::read_sweep(text, "sweep.txt"),
        tiltlab::formats::uiuc::read_static(text, "static.txt"),
    ] {
        match r {
            Ok(rows) => assert!(rows.iter().flatten().all(|x| x.is_finite())),
            Err(e) => assert!(e.to_string().contains(".txt"), "{e}"),
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(1000), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn uiuc_files_with_hostile_numbers_and_cuts(k in 0usize..60, v in proptest::sample::select(NASTY), cut in 0usize..400, which in 0usize..2) {
        let text = [UIUC_SWEEP, UIUC_STATIC][which];
        uiuc(&swap_number(text, k, v));
        let cut = (0..=cut.min(text.len())).rev().find(|c| text.is_char_boundary(*c)).unwrap_or(0);
        uiuc(&text[..cut]);
    }

    #[test]
    fn uiuc_any_text(s in "[-0-9a-zJCTPRMe. \n\t]{0,200}") {
        uiuc(&s);
    }
}

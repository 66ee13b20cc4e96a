//! `tiltlab replay` and `tiltlab replay-example`: the paper's validation workflow.

use std::path::{Path, PathBuf};

use tiltlab::formats::bench_csv::Calibration;
use tiltlab::formats::flight_log::FlightLog;
use tiltlab::studies::replay::{self, Corrections, ReplayRow, ReplaySummary};

fn read_text(path: &Path) -> Result<String, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    String::from_utf8(bytes).map_err(|e| {
        format!(
            "{}: not valid UTF-8 (byte {})",
            path.display(),
            e.utf8_error().valid_up_to()
        )
    })
}

/// Parses `a,b,c` into numbers, naming the option on error.
pub fn list(option: &str, text: &str) -> Result<Vec<f64>, String> {
    text.split(',')
        .enumerate()
        .map(|(i, s)| {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    format!(
                        "{option}: value {} (`{}`) is not a finite number",
                        i + 1,
                        s.trim()
                    )
                })
        })
        .collect()
}

/// `tiltlab replay`'s arguments.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Flight-log CSV: t_s, rpm_i | throttle_i_pct | pwm_i_us per motor, optional roll_rad, pitch_rad, yaw_rad.
    pub log: PathBuf,
    /// Scenario TOML giving the vehicle, environment and dt (its run inputs are not used).
    #[arg(long)]
    pub scenario: PathBuf,
    /// Bench CSV (throttle_pct,thrust_n) turning throttle or PWM into thrust and rpm.
    #[arg(long)]
    pub calibration: Option<PathBuf>,
    /// Factor on every motor's speed (the paper used 0.70).
    #[arg(long, default_value_t = 1.0)]
    pub rpm_scale: f64,
    /// Per-motor speed factors, comma-separated (the paper: 1,1.045,1,1).
    #[arg(long)]
    pub motor_rpm_scale: Option<String>,
    /// Per-motor change of arm length, mm, comma-separated.
    #[arg(long)]
    pub arm_delta_mm: Option<String>,
    /// Write simulated and measured angles per log row to this CSV.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Draw simulated against measured angles into this SVG.
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Print one JSON object (max_divergence_roll_rad, ...) instead of the summary.
    #[arg(long)]
    pub json: bool,
}

pub fn run(a: Args) -> Result<(ReplaySummary, Vec<ReplayRow>), String> {
    let sc = tiltlab::formats::scenario::load(&a.scenario).map_err(|e| e.to_string())?;
    let log_text = read_text(&a.log)?;
    let log =
        FlightLog::from_csv(&log_text, &a.log.display().to_string()).map_err(|e| e.to_string())?;
    let cal = match &a.calibration {
        None => None,
        Some(p) => Some(
            Calibration::from_csv(&read_text(p)?, &p.display().to_string())
                .map_err(|e| e.to_string())?,
        ),
    };
    let corrections = Corrections {
        rpm_scale: a.rpm_scale,
        motor_rpm_scale: match &a.motor_rpm_scale {
            Some(s) => list("--motor-rpm-scale", s)?,
            None => vec![],
        },
        arm_delta_m: match &a.arm_delta_mm {
            Some(s) => list("--arm-delta-mm", s)?
                .iter()
                .map(|mm| mm * 1e-3)
                .collect(),
            None => vec![],
        },
    };
    let option_name = |e: tiltlab::physics::ModelError| -> String {
        let s = e.to_string();
        for (field, flag) in [
            ("rpm_scale", "--rpm-scale"),
            ("motor_rpm_scale", "--motor-rpm-scale"),
            ("arm_delta_m", "--arm-delta-mm"),
            ("calibration", "--calibration"),
        ] {
            if let Some(rest) = s.strip_prefix(field) {
                return format!("{flag}{rest}");
            }
        }
        s
    };
    let (rows, summary) =
        replay::replay(&log, &sc, cal.as_ref(), &corrections).map_err(option_name)?;
    if let Some(path) = &a.csv {
        write_csv(path, &rows)?;
    }
    if let Some(path) = &a.svg {
        write_svg(path, &rows)?;
    }
    Ok((summary, rows))
}

fn write_csv(path: &Path, rows: &[ReplayRow]) -> Result<(), String> {
    let err = |e: csv::Error| format!("{}: {e}", path.display());
    let mut w = csv::Writer::from_path(path).map_err(err)?;
    let n = rows.first().map_or(0, |r| r.rpm.len());
    let mut header: Vec<String> = [
        "t_s",
        "sim_roll_rad",
        "sim_pitch_rad",
        "sim_yaw_rad",
        "meas_roll_rad",
        "meas_pitch_rad",
        "meas_yaw_rad",
    ]
    .map(String::from)
    .to_vec();
    header.extend((1..=n).map(|i| format!("rpm_{i}")));
    w.write_record(&header).map_err(err)?;
    for r in rows {
        let mut rec = vec![r.t_s.to_string()];
        rec.extend(r.simulated_rad.iter().map(|v| v.to_string()));
        rec.extend(
            r.measured_rad
                .iter()
                .map(|v| v.map(|x| x.to_string()).unwrap_or_default()),
        );
        rec.extend(r.rpm.iter().map(|v| v.to_string()));
        w.write_record(&rec).map_err(err)?;
    }
    w.flush().map_err(|e| format!("{}: {e}", path.display()))
}

fn write_svg(path: &Path, rows: &[ReplayRow]) -> Result<(), String> {
    let names = ["roll phi", "pitch theta", "yaw psi"];
    let panels: Vec<(String, Vec<super::paper::Series<'static>>)> = (0..3)
        .map(|k| {
            let sim = rows.iter().map(|r| (r.t_s, r.simulated_rad[k])).collect();
            let meas: Vec<(f64, f64)> = rows
                .iter()
                .filter_map(|r| r.measured_rad[k].map(|m| (r.t_s, m)))
                .collect();
            let mut s = vec![("simulated (rad)".to_owned(), sim, super::paper::COLOURS[0])];
            if !meas.is_empty() {
                s.push(("measured (rad)".to_owned(), meas, super::paper::COLOURS[1]));
            }
            (names[k].to_owned(), s)
        })
        .collect();
    super::paper::draw(path, "Replay: simulated against logged attitude", &panels)
}

/// Writes the shipped example into `dir`.
pub fn example(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let ex = replay::example().map_err(|e| e.to_string())?;
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let files = [
        ("vtail.toml", ex.scenario_toml),
        ("bench.csv", ex.bench_csv),
        ("log_exact.csv", ex.log_exact_csv),
        ("log_mismatch.csv", ex.log_mismatch_csv),
    ];
    let mut out = Vec::new();
    for (name, text) in files {
        let p = dir.join(name);
        std::fs::write(&p, text).map_err(|e| format!("{}: {e}", p.display()))?;
        out.push(p);
    }
    Ok(out)
}

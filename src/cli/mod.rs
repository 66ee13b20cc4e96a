//! Subcommands. Each returns `Err(one line)` on failure; `main` prints it.

/// `println!` that ends quietly when stdout is closed (`| head`) instead of panicking.
macro_rules! outln {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        if let Err(e) = writeln!(std::io::stdout().lock(), $($t)*) {
            if e.kind() == std::io::ErrorKind::BrokenPipe {
                // A closed reader (`| head`) is a normal end, not a failure.
                #[allow(clippy::exit)]
                std::process::exit(0);
            }
            return Err(format!("stdout: {e}"));
        }
    }};
}

mod analyse;
mod bench;
mod csv_out;
mod lesson;
mod mix;
mod paper;
mod replay;
mod sweep;
mod sweep_out;
mod sweep_preset;

use std::path::{Path, PathBuf};

use clap::{Parser, Subcommand};
use tiltlab::formats::per3::parse_per3;
use tiltlab::physics::presets::Preset;
use tiltlab::physics::run::Scenario;
use tiltlab::studies::experiments::{self, Experiment};

#[derive(Parser, Debug)]
#[command(
    name = "tiltlab",
    version,
    about = "Tilted-motor quadcopter flight model (McClanahan et al., V-tail quadcopter)"
)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run a scenario file and write one CSV row per step.
    Run {
        /// Scenario TOML file.
        scenario: PathBuf,
        /// Output CSV file (`-` for standard output).
        #[arg(long)]
        csv: PathBuf,
        /// Write only every Nth step (t = 0 and the last step always).
        #[arg(long, default_value_t = 1)]
        every: u64,
    },
    /// Print a built-in scenario as TOML (trim plus the paper's deltas).
    Scenario {
        /// normal, dihedral, vtail (the paper's), or a frame: quad-plus, hexa-x,
        /// hexa-x-ppnnpn, octo-x, y6, tricopter, hexa-tilted, quad-cg-aft.
        preset: tiltlab::physics::frames::VehiclePreset,
        /// hover, yaw, pitch, roll or disturbance.
        experiment: Experiment,
    },
    /// Run all of the paper's experiments, write CSVs and figures, print metrics.
    Paper {
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
        /// Print one JSON object instead of the table.
        #[arg(long)]
        json: bool,
    },
    /// Measure RK4 steps per second and a 10,000-run tilt sweep.
    Bench {
        #[arg(long)]
        json: bool,
        /// Threads for the sweep (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Also time the batched simulator with this many vehicles stepped
        /// side by side on one thread (`batch_steps_per_s`).
        #[arg(long, value_name = "N")]
        batch: Option<usize>,
    },
    /// One hour (or --hours) of uncontrolled flight from trim per preset: no NaN, or the guard's message.
    Longrun {
        #[arg(long, default_value_t = 1.0)]
        hours: f64,
        /// Fly under the stabilising controller (level attitude, height held).
        #[arg(long)]
        controller: bool,
        #[arg(long)]
        json: bool,
    },
    /// A grid of 1 to 3 parameters of a scenario's vehicle, each point trimmed and analysed, as CSV or Parquet (or --preset's tilt sweep).
    Sweep(sweep::Args),
    /// Replay a flight log through a scenario's vehicle and compare the attitude (paper Section III).
    Replay(replay::Args),
    /// Motor speeds that make a wanted body moment and thrust about trim (pseudo-inverse, as the controller).
    Mix(mix::Args),
    /// Write the shipped validation example (scenario, bench table, two logs), generated from the model.
    ReplayExample {
        #[arg(long, default_value = "assets/validation")]
        out_dir: PathBuf,
    },
    /// PX4 control-allocation geometry (CA_ROTOR* parameters).
    Px4 {
        #[command(subcommand)]
        command: Px4Command,
    },
    /// ArduPilot scripted custom frame (a Lua script of the motor mix).
    Ardupilot {
        #[command(subcommand)]
        command: ArdupilotCommand,
    },
    /// Trim, rank, authority, ACAI (Du et al. 2015), hover power and thrust-to-weight of a scenario's vehicle.
    Analyse(analyse::Args),
    /// Propeller data tools.
    Propeller {
        #[command(subcommand)]
        command: PropellerCommand,
    },
    /// Lesson files: check them (configurations trim, placeholders name real quantities).
    Lesson {
        #[command(subcommand)]
        command: lesson::Command,
    },
}

#[derive(Subcommand, Debug)]
enum Px4Command {
    /// Print a scenario's geometry as a QGroundControl parameter file.
    Export { scenario: PathBuf },
    /// Read PX4 parameters and print a scenario TOML (Table 1 mass and inertia, APC table, trim).
    Import { params: PathBuf },
}

#[derive(Subcommand, Debug)]
enum ArdupilotCommand {
    /// Print the Lua script of a scenario's motor mix (FRAME_CLASS 15, or 16 for rank-6 vehicles).
    Export { scenario: PathBuf },
}

#[derive(Subcommand, Debug)]
enum PropellerCommand {
    /// Convert an APC PER3 file into Tiltlab's CSV table (rpm, J, CT, CP; values unchanged).
    Convert {
        /// The PER3 `.dat` file.
        per3: PathBuf,
        /// Output CSV.
        #[arg(long)]
        out: PathBuf,
        /// Source note written at the top of the CSV.
        #[arg(long, default_value = "")]
        source_note: String,
    },
}

pub fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::Mix(args) => mix::run(&args),
        Command::Lesson { command } => lesson::run(&command),
        Command::Replay(args) => {
            let json = args.json;
            let (s, _) = replay::run(args)?;
            if json {
                outln!("{}", serde_json::to_string(&s).map_err(|e| e.to_string())?);
            } else {
                let show = |v: Option<f64>, at: Option<f64>| match (v, at) {
                    (Some(v), Some(t)) => format!("{v:.6} rad at t = {t:.3} s"),
                    _ => "not logged".to_owned(),
                };
                outln!("replayed {} rows over {:.3} s", s.rows, s.duration_s);
                outln!(
                    "max divergence roll : {}",
                    show(
                        s.max_divergence.roll.map(|d| d.rad),
                        s.max_divergence.roll.map(|d| d.at_s)
                    )
                );
                outln!(
                    "max divergence pitch: {}",
                    show(
                        s.max_divergence.pitch.map(|d| d.rad),
                        s.max_divergence.pitch.map(|d| d.at_s)
                    )
                );
                outln!(
                    "max divergence yaw  : {}",
                    show(
                        s.max_divergence.yaw.map(|d| d.rad),
                        s.max_divergence.yaw.map(|d| d.at_s)
                    )
                );
                if let Some(stop) = &s.stopped {
                    outln!("the simulation stopped early: {stop}");
                }
            }
            Ok(())
        }
        Command::Analyse(args) => {
            let a = analyse::analyse(&args)?;
            if args.json {
                outln!("{}", serde_json::to_string(&a).map_err(|e| e.to_string())?);
            } else {
                for line in analyse::report(&a) {
                    outln!("{line}");
                }
            }
            Ok(())
        }
        Command::ReplayExample { out_dir } => {
            for p in replay::example(&out_dir)? {
                outln!("wrote {}", p.display());
            }
            Ok(())
        }
        Command::Run {
            scenario,
            csv,
            every,
        } => {
            if every == 0 {
                return Err("--every: must be at least 1".into());
            }
            let sc = tiltlab::formats::scenario::load(&scenario).map_err(|e| e.to_string())?;
            let outcome = csv_out::write_run(&sc, &csv, every)?;
            for note in &outcome.notes {
                eprintln!("{}: {note}", scenario.display());
            }
            if let Some(stop) = outcome.stopped {
                return Err(format!(
                    "{}: {stop} ({} rows written to {})",
                    scenario.display(),
                    outcome.records,
                    csv.display()
                ));
            }
            Ok(())
        }
        Command::Scenario { preset, experiment } => {
            let sc = experiments::vehicle_scenario(
                preset,
                experiment,
                &tiltlab::formats::propeller_csv::apc_9x45mr(),
            )?;
            outln!(
                "{}{}",
                experiments::header_comment(&sc, preset),
                tiltlab::formats::scenario::ScenarioFile::from_scenario(&sc)
                    .to_toml()
                    .trim_end()
            );
            Ok(())
        }
        Command::Paper { out, json } => paper::run(&out, json),
        Command::Longrun {
            hours,
            controller,
            json,
        } => {
            if !(hours.is_finite() && hours > 0.0 && hours <= 100.0) {
                return Err(format!("--hours: must be within (0, 100], got {hours}"));
            }
            let runs: Vec<_> = tiltlab::studies::sweep::map_indexed(3, 0, |i| {
                tiltlab::studies::bench::long_run(Preset::ALL[i], hours * 3600.0, controller)
            });
            if json {
                outln!(
                    "{}",
                    serde_json::to_string(&runs).map_err(|e| e.to_string())?
                );
            } else {
                for r in &runs {
                    let end = r.stopped.as_deref().unwrap_or("completed");
                    outln!(
                        "{:<9} {:>10.1} s of {:>8.0} s, non-finite state seen: {}, max lean {:.2e} rad, max drift {:.3} m  ({end})",
                        r.preset,
                        r.simulated_s,
                        r.requested_s,
                        r.non_finite_seen,
                        r.max_lean_rad,
                        r.max_drift_m
                    );
                }
            }
            if runs.iter().any(|r| r.non_finite_seen) {
                return Err("a non-finite state got past the guard".into());
            }
            Ok(())
        }
        Command::Bench {
            json,
            threads,
            batch,
        } => bench::run(json, threads, batch),
        Command::Sweep(args) => sweep::run(&args),
        Command::Px4 {
            command: Px4Command::Export { scenario },
        } => {
            // KM is taken at the run's base speeds; a vehicle with no trim has none to give.
            let (sc, rpm) = scenario_at_base_speeds(&scenario, "KM")?;
            let rotors = tiltlab::formats::px4::rotors(&sc.vehicle, &rpm)
                .map_err(|e| format!("{}: {e}", scenario.display()))?;
            let text = tiltlab::formats::px4::export_params(
                &rotors,
                &format!("from {} (KM at the run's base speeds)", scenario.display()),
            );
            outln!("{}", text.trim_end());
            Ok(())
        }
        Command::Ardupilot {
            command: ArdupilotCommand::Export { scenario },
        } => {
            // The drag-torque ratios are taken at the run's base speeds.
            let (sc, rpm) = scenario_at_base_speeds(&scenario, "the yaw factors")?;
            let frame = tiltlab::formats::ardupilot::frame(&sc.vehicle, &rpm)
                .map_err(|e| format!("{}: {e}", scenario.display()))?;
            let text = frame.to_lua(
                &sc.name,
                &format!(
                    "from {} (drag torque at the run's base speeds)",
                    scenario.display()
                ),
            );
            outln!("{}", text.trim_end());
            Ok(())
        }
        Command::Px4 {
            command: Px4Command::Import { params },
        } => {
            let text = std::fs::read_to_string(&params)
                .map_err(|e| format!("{}: {e}", params.display()))?;
            let sc = px4_import(&text).map_err(|e| format!("{}: {e}", params.display()))?;
            outln!("# Imported by tiltlab px4 import from {}: geometry and spins from PX4,\n# mass and inertia from the paper's Table 1, APC 9x4.5MR table, trim.", params.display());
            outln!(
                "{}",
                tiltlab::formats::scenario::ScenarioFile::from_scenario(&sc)
                    .to_toml()
                    .trim_end()
            );
            Ok(())
        }
        Command::Propeller {
            command:
                PropellerCommand::Convert {
                    per3,
                    out,
                    source_note,
                },
        } => {
            let bytes = std::fs::read(&per3).map_err(|e| format!("{}: {e}", per3.display()))?;
            let name = per3
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            let table =
                parse_per3(&bytes, &per3.display().to_string()).map_err(|e| e.to_string())?;
            let mut note = format!(
                "Derived by `tiltlab propeller convert` from {name}; (rpm, J, CT, CP) unchanged."
            );
            if !source_note.is_empty() {
                note.push('\n');
                note.push_str(&source_note);
            }
            std::fs::write(&out, tiltlab::formats::propeller_csv::write(&table, &note))
                .map_err(|e| format!("{}: {e}", out.display()))?;
            Ok(())
        }
    }
}

/// A scenario file and its run's base speeds (the trim, or the speeds
/// given), which `what` needs; a vehicle with no trim is said so.
fn scenario_at_base_speeds(path: &Path, what: &str) -> Result<(Scenario, Vec<f64>), String> {
    let sc = tiltlab::formats::scenario::load(path).map_err(|e| e.to_string())?;
    let rpm = sc.base_rpm().map_err(|e| {
        format!(
            "{}: {what} needs the motor speeds: {e}; give run.base_rpm explicitly",
            path.display()
        )
    })?;
    Ok((sc, rpm))
}

/// `tiltlab px4 import`: the scenario of a PX4 parameter file.
pub fn px4_import(text: &str) -> Result<Scenario, String> {
    tiltlab::formats::px4::scenario_from_params(text).map_err(|e| e.to_string())
}

//! Subcommands. Each returns `Err(one line)` on failure; `main` prints it.

mod bench;
mod csv_out;
mod paper;

use std::path::PathBuf;

use clap::{Parser, Subcommand};
use tiltlab::physics::experiments::{self, Experiment};
use tiltlab::physics::per3::parse_per3;
use tiltlab::physics::presets::Preset;
use tiltlab::physics::propeller::Propeller;
use tiltlab::physics::scenario::Scenario;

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
        /// normal, dihedral or vtail.
        preset: String,
        /// hover, yaw, pitch, roll or disturbance.
        experiment: String,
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
    },
    /// Propeller data tools.
    Propeller {
        #[command(subcommand)]
        command: PropellerCommand,
    },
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
        Command::Run {
            scenario,
            csv,
            every,
        } => {
            if every == 0 {
                return Err("--every: must be at least 1".into());
            }
            let sc = Scenario::load(&scenario)?;
            let outcome = csv_out::write_run(&sc, &csv, every)?;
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
            let p = Preset::from_key(&preset)
                .ok_or_else(|| format!("preset `{preset}`: expected normal, dihedral or vtail"))?;
            let e = Experiment::from_key(&experiment).ok_or_else(|| {
                format!(
                    "experiment `{experiment}`: expected hover, yaw, pitch, roll or disturbance"
                )
            })?;
            let sc = experiments::scenario(p, e, &Propeller::apc_9x45mr());
            print!("{}", scenario_header(&sc));
            print!("{}", sc.to_file().to_toml());
            Ok(())
        }
        Command::Paper { out, json } => paper::run(&out, json),
        Command::Bench { json, threads } => bench::run(json, threads),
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
            std::fs::write(&out, table.to_csv(&note))
                .map_err(|e| format!("{}: {e}", out.display()))?;
            Ok(())
        }
    }
}

fn scenario_header(sc: &Scenario) -> String {
    format!(
        "# Tiltlab built-in scenario `{}`: the paper's Table 1 vehicle with the APC 9x4.5MR table,\n\
         # base speeds from the computed trim, the paper's deltas on top.\n",
        sc.name
    )
}

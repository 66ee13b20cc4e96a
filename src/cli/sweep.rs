//! `tiltlab sweep`: a grid of one to three parameters of a scenario's
//! vehicle ([`tiltlab::studies::grid`]), each point trimmed and analysed as
//! `tiltlab analyse` does (and, with `--fly`, flown through one of the
//! paper's manoeuvres), written as CSV or Parquet; `--shard K/N` writes the
//! K-th of N contiguous parts of the rows. `--preset` keeps the older
//! V-tail / dihedral tilt sweep ([`super::sweep_preset`]).
//!
//! Rows are computed in chunks of [`CHUNK_ROWS`] with
//! [`tiltlab::studies::sweep::map_indexed`] (the same bits on any number of
//! threads) and written as each chunk ends, so memory does not grow with
//! the grid.

use std::io::IsTerminal as _;
use std::path::PathBuf;

use tiltlab::physics::control::DEFAULT_MAX_RPM;
use tiltlab::physics::presets::Preset;
use tiltlab::physics::{Environment, Vehicle};
use tiltlab::studies::experiments::{self, Experiment};
use tiltlab::studies::grid::{parse_shard, shard_range, Grid};

use super::sweep_out::{Cell, Column, Kind, Sink};

/// Rows computed (and a Parquet row group written) at a time.
pub const CHUNK_ROWS: u64 = 16_384;

/// `tiltlab sweep`'s arguments.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scenario TOML whose vehicle and environment the grid starts from (its run is not used).
    pub scenario: Option<PathBuf>,
    /// NAME=VALUES, one to three times (the grid is their cartesian product,
    /// the first varying slowest): NAME is motors.SEL.tilt_x_deg,
    /// motors.SEL.tilt_y_deg, motors.SEL.position_m.x (.y, .z),
    /// arm_length_m, mass_kg or max_rpm, SEL a motor number (1-based),
    /// several as 1,3 or 1+3, or all; VALUES is START:STOP:COUNT (both ends
    /// included), V1,V2,... or V.
    #[arg(long = "param")]
    pub params: Vec<String>,
    /// Output file: .csv or .parquet (by extension, or --format); `-` or
    /// none: CSV on standard output.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// csv or parquet (default: from --out's extension).
    #[arg(long)]
    pub format: Option<String>,
    /// K/N: write only the K-th (1-based) of N contiguous, equal parts of the rows.
    #[arg(long)]
    pub shard: Option<String>,
    /// Also fly every trimmed point through this manoeuvre (yaw, pitch,
    /// roll, disturbance) and record its peak body rate.
    #[arg(long)]
    pub fly: Option<Experiment>,
    /// Threads (default: all cores); the output is the same for any number.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Highest motor speed the authority and ACAI may use, rpm (a max_rpm --param overrides it).
    #[arg(long, default_value_t = DEFAULT_MAX_RPM)]
    pub max_rpm: f64,
    /// The older sweep: vtail (rear axes toward each other) or dihedral (every axis toward the centre).
    #[arg(long)]
    pub preset: Option<Preset>,
    /// With --preset: START:STOP:STEP in degrees, inclusive (default 0:45:1).
    #[arg(long = "tilt-deg")]
    pub tilt_deg: Option<String>,
    /// With --preset: print JSON.
    #[arg(long)]
    pub json: bool,
}

/// Runs `tiltlab sweep`.
pub fn run(args: &Args) -> Result<(), String> {
    match (&args.preset, &args.scenario) {
        (Some(p), None) => {
            if !args.params.is_empty() || args.out.is_some() || args.shard.is_some() {
                return Err(
                    "--preset: the preset sweep takes --tilt-deg, --max-rpm and --json; --param, --out and --shard need a SCENARIO.toml instead".into(),
                );
            }
            let tilt = args.tilt_deg.as_deref().unwrap_or("0:45:1");
            super::sweep_preset::sweep(*p, tilt, args.max_rpm, args.json)
        }
        (Some(_), Some(_)) => {
            Err("--preset: give either a SCENARIO.toml with --param or --preset, not both".into())
        }
        (None, None) => Err(
            "sweep: give a SCENARIO.toml and one to three --param NAME=START:STOP:COUNT (or --preset vtail|dihedral)".into(),
        ),
        (None, Some(path)) => {
            if args.tilt_deg.is_some() || args.json {
                return Err("--tilt-deg and --json go with --preset; a grid sweep writes --out".into());
            }
            grid_sweep(args, path)
        }
    }
}

/// Output format of `args`.
fn format(args: &Args) -> Result<bool, String> {
    let ext = args
        .out
        .as_ref()
        .and_then(|p| p.extension())
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    match (args.format.as_deref(), ext.as_deref()) {
        (Some("parquet"), _) => Ok(true),
        (Some("csv"), _) => Ok(false),
        (Some(f), _) => Err(format!("--format: csv or parquet, got `{f}`")),
        (None, Some("parquet")) => Ok(true),
        (None, _) => Ok(false),
    }
}

/// The columns of a grid sweep of `grid` over `motors` motors.
pub fn columns(grid: &Grid, motors: usize, fly: Option<Experiment>) -> Vec<Column> {
    let mut c: Vec<Column> = grid
        .params
        .iter()
        .map(|p| Column::new(&p.name, Kind::F64, false))
        .collect();
    c.push(Column::new("trimmed", Kind::Bool, false));
    for i in 1..=motors {
        c.push(Column::new(format!("m{i}_trim_rpm"), Kind::F64, true));
    }
    for (name, kind) in [
        ("trim_residual_force_n", Kind::F64),
        ("trim_residual_moment_n_m", Kind::F64),
        ("rank", Kind::I32),
        ("roll_authority_n_m", Kind::F64),
        ("pitch_authority_n_m", Kind::F64),
        ("yaw_authority_n_m", Kind::F64),
        ("acai", Kind::F64),
        ("controllable", Kind::Bool),
        ("hover_power_w", Kind::F64),
        ("thrust_to_weight", Kind::F64),
    ] {
        c.push(Column::new(name, kind, true));
    }
    if let Some(e) = fly {
        c.push(Column::new(
            format!("{}_peak_rate_rad_s", e.key()),
            Kind::F64,
            true,
        ));
    }
    c.push(Column::new("error", Kind::Str, true));
    c
}

/// What a sweep point is computed from.
struct Base<'a> {
    grid: &'a Grid,
    vehicle: &'a Vehicle,
    env: &'a Environment,
    max_rpm: f64,
    fly: Option<Experiment>,
    name: &'a str,
    /// How many columns a row has (`columns`).
    width: usize,
}

/// The row of grid row `row`, and the trimmed vehicle to fly there (with `--fly`).
fn row(b: &Base<'_>, row: u64) -> (Vec<Cell>, Option<Vehicle>) {
    let point = b.grid.point(row);
    let (v, max_rpm) = b.grid.apply(b.vehicle, b.max_rpm, &point);
    let mut cells: Vec<Cell> = point.iter().map(|x| Cell::F64(*x)).collect();
    let n = v.motors.len();
    let analysis = v
        .validate()
        .map_err(|e| e.to_string())
        .and_then(|()| super::analyse::analyse_vehicle(b.name, &v, b.env, max_rpm, &[], false));
    let a = match analysis {
        Ok(a) => a,
        Err(e) => {
            cells.push(Cell::Bool(false));
            // Every other column empty, the reason in the last (`error`).
            cells.resize(b.width - 1, Cell::Empty);
            cells.push(Cell::Str(e));
            return (cells, None);
        }
    };
    let opt = |x: Option<f64>| x.map_or(Cell::Empty, Cell::F64);
    cells.push(Cell::Bool(a.trim_rpm.is_some()));
    match &a.trim_rpm {
        Some(rpm) => cells.extend(rpm.iter().map(|r| Cell::F64(*r))),
        None => cells.extend(std::iter::repeat_n(Cell::Empty, n)),
    }
    let au = a.authority_n_m.as_ref();
    cells.extend([
        Cell::F64(a.trim_residual_force_n),
        Cell::F64(a.trim_residual_moment_n_m),
        Cell::I32(i32::try_from(a.rank).unwrap_or(i32::MAX)),
        opt(au.map(|x| x.roll)),
        opt(au.map(|x| x.pitch)),
        opt(au.map(|x| x.yaw)),
        Cell::F64(a.acai),
        Cell::Bool(a.controllable),
        opt(a.hover_power_w),
        Cell::F64(a.thrust_to_weight),
    ]);
    let mut to_fly = None;
    if b.fly.is_some() {
        // Filled in by `fly_rows`, which flies the chunk's trimmed points together.
        cells.push(Cell::Empty);
        if a.trim_rpm.is_some() {
            to_fly = Some(v);
        }
    }
    cells.push(a.trim_error.clone().map_or(Cell::Empty, Cell::Str));
    debug_assert_eq!(cells.len(), b.width);
    (cells, to_fly)
}

/// Flies each row's trimmed vehicle from trim through `e` (side by side,
/// [`tiltlab::studies::sweep::fly_indexed`]) and writes its peak body rate
/// into the row's `--fly` column and why the flight stopped early, if it
/// did, into its `error` column.
fn fly_rows(
    rows: Vec<(Vec<Cell>, Option<Vehicle>)>,
    env: &Environment,
    e: Experiment,
    threads: usize,
) -> Vec<Vec<Cell>> {
    let flights: Vec<(usize, &Vehicle)> = rows
        .iter()
        .enumerate()
        .filter_map(|(i, (_, v))| v.as_ref().map(|v| (i, v)))
        .collect();
    let make = |k: usize| {
        let v = flights[k].1;
        let mut sc = experiments::scenario(Preset::Normal, e, &v.motors[0].propeller);
        sc.vehicle = v.clone();
        sc.environment = *env;
        sc
    };
    let flown = tiltlab::studies::sweep::fly_indexed(
        flights.len(),
        threads,
        make,
        |_| experiments::PeakRate::of_manoeuvre(e),
        |p, r| p.push(r),
    );
    let rows_flown: Vec<usize> = flights.iter().map(|(i, _)| *i).collect();
    let mut rows: Vec<Vec<Cell>> = rows.into_iter().map(|(cells, _)| cells).collect();
    for (i, result) in rows_flown.into_iter().zip(flown) {
        let (peak, why) = match result {
            Ok((p, outcome)) => (
                Cell::F64(p.peak_rad_s),
                outcome.stopped.map(|s| format!("--fly {e}: {s}")),
            ),
            Err(err) => (Cell::Empty, Some(format!("--fly {e}: {err}"))),
        };
        let n = rows[i].len();
        rows[i][n - 2] = peak;
        rows[i][n - 1] = why.map_or(Cell::Empty, Cell::Str);
    }
    rows
}

fn grid_sweep(args: &Args, path: &std::path::Path) -> Result<(), String> {
    let parquet = format(args)?;
    super::analyse::check_max_rpm(args.max_rpm)?;
    let (k, n) = match &args.shard {
        Some(s) => parse_shard(s)?,
        None => (1, 1),
    };
    let sc = tiltlab::formats::scenario::load(path).map_err(|e| e.to_string())?;
    let grid = Grid::parse(&args.params, &sc.vehicle)?;
    if let Some(e) = args.fly {
        if e.delta_rpm().is_some() && sc.vehicle.motors.len() != 4 {
            return Err(format!(
                "--fly {e}: the paper's rpm pulses name motors M1..M4; this vehicle has {} motors (use --fly disturbance)",
                sc.vehicle.motors.len()
            ));
        }
    }
    let out = args.out.clone().unwrap_or_else(|| PathBuf::from("-"));
    if parquet && out.as_os_str() == "-" {
        return Err("--format parquet: needs --out FILE.parquet (not standard output)".into());
    }
    let columns = columns(&grid, sc.vehicle.motors.len(), args.fly);
    let mut sink = if parquet {
        Sink::parquet(&out, &columns)?
    } else {
        Sink::csv(&out, &columns)?
    };
    let (start, end) = shard_range(grid.rows(), k, n);
    let name = path.display().to_string();
    let base = Base {
        grid: &grid,
        vehicle: &sc.vehicle,
        env: &sc.environment,
        max_rpm: args.max_rpm,
        fly: args.fly,
        name: &name,
        width: columns.len(),
    };
    let bar = if std::io::stderr().is_terminal() {
        let bar = indicatif::ProgressBar::new(end - start);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{bar:40} {human_pos}/{human_len} points, {per_sec}, {eta} left",
        ) {
            bar.set_style(style);
        }
        bar
    } else {
        indicatif::ProgressBar::hidden()
    };
    let threads = args.threads.unwrap_or(0);
    let mut at = start;
    while at < end {
        let len = CHUNK_ROWS.min(end - at);
        let rows = tiltlab::studies::sweep::map_indexed(len as usize, threads, |j| {
            row(&base, at + j as u64)
        });
        let rows = match args.fly {
            Some(e) => fly_rows(rows, &sc.environment, e, threads),
            None => rows.into_iter().map(|(cells, _)| cells).collect(),
        };
        sink.write(&rows)
            .map_err(|e| format!("{}: {e}", out.display()))?;
        bar.inc(len);
        at += len;
    }
    bar.finish_and_clear();
    sink.finish().map_err(|e| format!("{}: {e}", out.display()))
}

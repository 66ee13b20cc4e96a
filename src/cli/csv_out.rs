//! `tiltlab run --csv`: runs a scenario and writes the run CSV
//! ([`tiltlab::formats::run_csv`]) to a file or standard output.

use std::io::Write;
use std::path::Path;

use tiltlab::formats::run_csv::{header, write_record};
use tiltlab::physics::{ModelError, RunOutcome, Scenario};

/// Why a run could not be written: the model refused it, or the output failed.
enum RunCsvError {
    Model(ModelError),
    Io(std::io::Error),
}

impl From<ModelError> for RunCsvError {
    fn from(e: ModelError) -> Self {
        Self::Model(e)
    }
}

/// Runs `sc` and writes the CSV to `path` (`-` for standard output).
pub fn write_run(sc: &Scenario, path: &Path, every: u64) -> Result<RunOutcome, String> {
    let io_err = |e: std::io::Error| format!("{}: {e}", path.display());
    let sink: Box<dyn Write> = if path.as_os_str() == "-" {
        Box::new(std::io::stdout().lock())
    } else {
        Box::new(std::fs::File::create(path).map_err(io_err)?)
    };
    let mut out = std::io::BufWriter::new(sink);
    writeln!(out, "{}", header(sc.vehicle.motors.len()).join(",")).map_err(io_err)?;
    let mut line = String::new();
    let outcome = sc
        .run(every, |r| {
            line.clear();
            write_record(&mut line, r);
            out.write_all(line.as_bytes()).map_err(RunCsvError::Io)
        })
        .map_err(|e| match e {
            RunCsvError::Model(e) => format!("{}: {e}", sc.name),
            RunCsvError::Io(e) => io_err(e),
        })?;
    out.flush().map_err(io_err)?;
    Ok(outcome)
}

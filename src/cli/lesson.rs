//! `tiltlab lesson check FILE...`: validates lesson files (the format of
//! `tiltlab::studies::lessons`): every key, section and placeholder, the
//! choices, and that every step's configuration trims. Errors name the file,
//! the step and the key.

use std::path::PathBuf;

use tiltlab::studies::lessons::Lesson;

/// `tiltlab lesson`'s subcommands.
#[derive(clap::Subcommand, Debug)]
pub enum Command {
    /// Check lesson files; prints one line per file, fails on the first bad one's error.
    Check {
        /// Lesson TOML files (e.g. assets/lessons/*.toml).
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
}

/// Checks each file; all are checked, and every error is printed.
pub fn run(command: &Command) -> Result<(), String> {
    let Command::Check { files } = command;
    let mut errors = Vec::new();
    for path in files {
        let name = path.display().to_string();
        let checked = std::fs::read_to_string(path)
            .map_err(|e| format!("{name}: cannot read: {e}"))
            .and_then(|text| {
                let lesson =
                    Lesson::from_toml(&text).map_err(|e| e.in_file(name.clone()).to_string())?;
                lesson
                    .check()
                    .map_err(|e| e.in_file(name.clone()).to_string())?;
                Ok(lesson)
            });
        match checked {
            Ok(l) => outln!("{name}: ok ({}: {} steps)", l.id, l.steps.len()),
            Err(e) => {
                eprintln!("{e}");
                errors.push(e);
            }
        }
    }
    match errors.len() {
        0 => Ok(()),
        n => Err(format!(
            "{n} of {} lesson files have errors (above)",
            files.len()
        )),
    }
}

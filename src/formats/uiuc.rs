//! The UIUC Propeller Data Site's measured files for the two APC Slow Flyer
//! propellers the library also has computed tables for (`apc-9x4.7sf`,
//! `apc-10x4.7sf`): wind-tunnel J sweeps (`J CT CP eta`, at about the rpm in
//! the file name) and static tests (`RPM CT CP`). The files ship unchanged
//! in `assets/propellers/uiuc/` (sources and SHA-256 in
//! `assets/propellers/README.md`); these are measurements, APC's are
//! computed, and the app draws them side by side.

use crate::formats::FormatError;

/// One wind-tunnel sweep: J, CT, CP at about `rpm`.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// The file it was read from.
    pub file: &'static str,
    /// The speed in the file name, rpm.
    pub rpm: f64,
    /// `[J, CT, CP]` per row, in the file's order.
    pub points: Vec<[f64; 3]>,
}

/// Every measurement of one propeller.
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    /// The library id of the same propeller (`apc-10x4.7sf`).
    pub id: &'static str,
    pub sweeps: Vec<Sweep>,
    /// `[rpm, CT, CP]` of the static test (J = 0).
    pub static_points: Vec<[f64; 3]>,
    /// The static test's file.
    pub static_file: &'static str,
}

/// Where the measurements come from.
pub const SOURCE: &str = "UIUC Propeller Data Site (Brandt, Deters, Ananda, Dantsker, Selig), \
                          measured in the wind tunnel and on the static stand";

macro_rules! uiuc {
    ($name:literal) => {
        (
            concat!("assets/propellers/uiuc/", $name),
            include_str!(concat!("../../assets/propellers/uiuc/", $name)),
        )
    };
}

/// The shipped files: (path, text), per library id.
const FILES: &[(&str, &[(&str, &str)])] = &[
    (
        "apc-9x4.7sf",
        &[
            uiuc!("apcsf_9x4.7_static_kt1032.txt"),
            uiuc!("apcsf_9x4.7_kt1033_4008.txt"),
            uiuc!("apcsf_9x4.7_kt1034_5013.txt"),
            uiuc!("apcsf_9x4.7_kt1035_6029.txt"),
            uiuc!("apcsf_9x4.7_kt1036_6004.txt"),
            uiuc!("apcsf_9x4.7_kt1037_6815.txt"),
            uiuc!("apcsf_9x4.7_kt1038_6819.txt"),
        ],
    ),
    (
        "apc-10x4.7sf",
        &[
            uiuc!("apcsf_10x4.7_static_kt0835.txt"),
            uiuc!("apcsf_10x4.7_kt0836_4014.txt"),
            uiuc!("apcsf_10x4.7_kt0837_5018.txt"),
            uiuc!("apcsf_10x4.7_rd0838_4997.txt"),
            uiuc!("apcsf_10x4.7_rd0839_6023.txt"),
            uiuc!("apcsf_10x4.7_rd0840_6020.txt"),
            uiuc!("apcsf_10x4.7_rd0841_6512.txt"),
            uiuc!("apcsf_10x4.7_rd0842_6513.txt"),
        ],
    ),
];

// `measured` keeps one reading per entry of FILES.
const _: () = assert!(FILES.len() == 2);

/// The library ids with measurements.
pub fn measured_ids() -> impl Iterator<Item = &'static str> {
    FILES.iter().map(|(id, _)| *id)
}

/// The measurements of library propeller `id`, if UIUC has any (read from
/// the shipped files once, then kept; an error names the file and line).
pub fn measured(id: &str) -> Option<Result<&'static Measured, FormatError>> {
    static READ: [std::sync::OnceLock<Result<Measured, FormatError>>; 2] =
        [const { std::sync::OnceLock::new() }; 2];
    let k = FILES.iter().position(|(i, _)| *i == id)?;
    let (id, files) = FILES[k];
    Some(
        READ[k]
            .get_or_init(|| read_all(id, files))
            .as_ref()
            .map_err(Clone::clone),
    )
}

fn read_all(id: &'static str, files: &[(&'static str, &str)]) -> Result<Measured, FormatError> {
    let mut m = Measured {
        id,
        sweeps: Vec::new(),
        static_points: Vec::new(),
        static_file: "",
    };
    for (path, text) in files {
        if path.contains("_static_") {
            m.static_points = read_static(text, path)?;
            m.static_file = path;
        } else {
            m.sweeps.push(Sweep {
                file: path,
                rpm: rpm_in_name(path)?,
                points: read_sweep(text, path)?,
            });
        }
    }
    Ok(m)
}

/// The speed at the end of a sweep's file name (`..._4997.txt`), rpm.
pub fn rpm_in_name(path: &str) -> Result<f64, FormatError> {
    let stem = path.rsplit('/').next().unwrap_or(path);
    let stem = stem.strip_suffix(".txt").unwrap_or(stem);
    stem.rsplit('_')
        .next()
        .and_then(|r| r.parse::<f64>().ok())
        .filter(|r| r.is_finite() && *r > 0.0)
        .ok_or_else(|| FormatError::line(path, 0, "no speed (rpm) at the end of the file name"))
}

/// A J sweep: header `J CT CP eta`, then rows of four numbers.
pub fn read_sweep(text: &str, file: &str) -> Result<Vec<[f64; 3]>, FormatError> {
    let rows = read_rows(text, file, &["J", "CT", "CP", "eta"])?;
    for (line, r) in &rows {
        if !(0.0..=5.0).contains(&r[0]) {
            return Err(FormatError::line(
                file,
                *line,
                format!("J must be within 0..=5, got {}", r[0]),
            ));
        }
    }
    Ok(rows.into_iter().map(|(_, r)| [r[0], r[1], r[2]]).collect())
}

/// A static test: header `RPM CT CP`, then rows of three numbers.
pub fn read_static(text: &str, file: &str) -> Result<Vec<[f64; 3]>, FormatError> {
    let rows = read_rows(text, file, &["RPM", "CT", "CP"])?;
    for (line, r) in &rows {
        if !(r[0] > 0.0 && r[0] <= 100_000.0) {
            return Err(FormatError::line(
                file,
                *line,
                format!("RPM must be within 0..=100000, got {}", r[0]),
            ));
        }
    }
    Ok(rows.into_iter().map(|(_, r)| [r[0], r[1], r[2]]).collect())
}

/// The rows under a header of `columns`, each with its 1-based line; CT
/// and CP are checked (finite, within +-1; CP above -1).
fn read_rows(
    text: &str,
    file: &str,
    columns: &[&str],
) -> Result<Vec<(usize, Vec<f64>)>, FormatError> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines
        .next()
        .ok_or_else(|| FormatError::line(file, 0, "empty file"))?;
    let got: Vec<&str> = header.split_whitespace().collect();
    if got != columns {
        return Err(FormatError::line(
            file,
            1,
            format!(
                "expected the columns `{}`, got `{}`",
                columns.join(" "),
                got.join(" ")
            ),
        ));
    }
    let mut rows = Vec::new();
    for (i, l) in lines {
        let line = i + 1;
        let values: Vec<f64> = l
            .split_whitespace()
            .map(|v| {
                v.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| {
                        FormatError::line(file, line, format!("`{v}` is not a finite number"))
                    })
            })
            .collect::<Result<_, _>>()?;
        if values.len() != columns.len() {
            return Err(FormatError::line(
                file,
                line,
                format!("expected {} values, got {}", columns.len(), values.len()),
            ));
        }
        for (k, name) in [(1, "CT"), (2, "CP")] {
            if values[k].abs() > 1.0 {
                return Err(FormatError::line(
                    file,
                    line,
                    format!("{name} must be within +-1, got {}", values[k]),
                ));
            }
        }
        rows.push((line, values));
    }
    if rows.is_empty() {
        return Err(FormatError::line(file, 0, "no rows under the header"));
    }
    Ok(rows)
}

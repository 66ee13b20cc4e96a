//! UIUC's measured files: the shipped copies are the source's bytes, the
//! reader gives the files' own values, and malformed files are refused with
//! the file and line named.

use tiltlab::formats::uiuc::{measured, measured_ids, read_static, read_sweep, rpm_in_name};

const SHARED: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../shared/data/propellers/uiuc"
);

#[test]
fn the_shipped_files_are_the_sources_bytes() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/propellers/uiuc");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap().flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        n += 1;
        let source = std::path::Path::new(SHARED).join(&name);
        // The shared folder is there on the developers' machines; CI's clone
        // has only the copies, which the value checks below pin.
        if let Ok(original) = std::fs::read(&source) {
            assert_eq!(std::fs::read(e.path()).unwrap(), original, "{name}");
        }
    }
    assert_eq!(n, 15, "seven 9x4.7 and eight 10x4.7 files");
}

#[test]
fn the_reader_gives_the_files_values() {
    let ids: Vec<_> = measured_ids().collect();
    assert_eq!(ids, ["apc-9x4.7sf", "apc-10x4.7sf"]);
    let small = measured("apc-9x4.7sf").unwrap().unwrap();
    assert_eq!(small.sweeps.len(), 6);
    let first = &small.sweeps[0];
    assert_eq!(first.rpm, 4008.0);
    // `apcsf_9x4.7_kt1033_4008.txt`, first row: 0.162 0.0980 0.0465 0.342.
    assert_eq!(first.points[0], [0.162, 0.0980, 0.0465]);
    let s6004 = small.sweeps.iter().find(|s| s.rpm == 6004.0).unwrap();
    // `apcsf_9x4.7_kt1036_6004.txt`: 12 rows, the last 0.753 -0.0376 0.0082 -3.436.
    assert_eq!(s6004.points.len(), 12);
    assert_eq!(s6004.points[11], [0.753, -0.0376, 0.0082]);
    let big = measured("apc-10x4.7sf").unwrap().unwrap();
    assert_eq!(big.sweeps.len(), 7);
    // `apcsf_10x4.7_static_kt0835.txt`: first 2377 0.1059 0.0431, last 6528 0.1299 0.0531.
    assert_eq!(big.static_points[0], [2377.0, 0.1059, 0.0431]);
    assert_eq!(*big.static_points.last().unwrap(), [6528.0, 0.1299, 0.0531]);
    assert!(
        measured("apc-9x4.5mr").is_none(),
        "UIUC has no data for the 9x4.5MR"
    );
    // Measured and computed agree roughly at rest (CT within 15 %): the same propeller.
    let apc = tiltlab::formats::propeller_library::get("apc-10x4.7sf").unwrap();
    let ct_apc = apc.static_coefficients(5000.0).ct;
    let ct_uiuc = big
        .static_points
        .iter()
        .min_by_key(|r| (r[0] - 5000.0).abs() as i64)
        .unwrap()[1];
    assert!(
        (ct_apc - ct_uiuc).abs() < 0.15 * ct_uiuc,
        "APC {ct_apc}, UIUC {ct_uiuc}"
    );
}

#[test]
fn malformed_files_are_refused_naming_file_and_line() {
    for (text, needle) in [
        ("", "empty"),
        (
            "J CT CP\n0.1 0.1 0.05\n",
            "expected the columns `J CT CP eta`",
        ),
        ("J CT CP eta\n", "no rows"),
        (
            "J CT CP eta\n0.1 0.1 NaN 0.3\n",
            "line 2: `NaN` is not a finite number",
        ),
        (
            "J CT CP eta\n0.1 0.1 0.05\n",
            "line 2: expected 4 values, got 3",
        ),
        ("J CT CP eta\n-0.1 0.1 0.05 0.3\n", "J must be within"),
        ("J CT CP eta\n0.1 7 0.05 0.3\n", "CT must be within"),
        ("J CT CP eta\n0.1 0.1 inf 0.3\n", "not a finite number"),
    ] {
        let e = read_sweep(text, "x_1000.txt").unwrap_err().to_string();
        assert!(
            e.contains("x_1000.txt") && e.contains(needle),
            "{text:?}: {e}"
        );
    }
    let e = read_static("RPM CT CP\n0 0.1 0.05\n", "s.txt")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("s.txt") && e.contains("RPM must be within"),
        "{e}"
    );
    let e = rpm_in_name("apcsf_9x4.7_kt1033.txt")
        .unwrap_err()
        .to_string();
    assert!(e.contains("file name"), "{e}");
    assert_eq!(
        rpm_in_name("a/apcsf_9x4.7_kt1033_4008.txt").unwrap(),
        4008.0
    );
}

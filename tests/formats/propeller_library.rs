//! The shipped propeller library against APC's files, and `data = "apc-SIZE"`
//! in scenario files.

use std::path::Path;

use tiltlab::formats::per3::parse_per3;
use tiltlab::formats::propeller_library::{self, ENTRIES};
use tiltlab::formats::scenario::ScenarioFile;
use tiltlab::physics::propeller::PropellerKind;

fn repo(path: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

#[test]
fn every_shipped_table_equals_its_apc_file_value_for_value() {
    assert_eq!(ENTRIES.len(), 12);
    for e in ENTRIES {
        let source = std::fs::read(repo(e.source_path)).unwrap();
        let from_source = parse_per3(&source, e.source_path).unwrap();
        let shipped = std::fs::read_to_string(repo(e.csv_path)).unwrap();
        // The file on disk is the one this build embeds.
        assert_eq!(
            propeller_library::embedded_csv(e.id),
            Some(shipped.as_str())
        );
        let p = propeller_library::get(e.id).unwrap();
        let PropellerKind::Table(t) = &p.kind else {
            panic!("{}: a table expected", e.id)
        };
        assert_eq!(
            **t, from_source,
            "{} differs from {}",
            e.csv_path, e.source_path
        );
        assert_eq!(propeller_library::parse(e.id, &shipped).unwrap(), p);
        // Converted by the project's converter, naming the source.
        let file = Path::new(e.source_path)
            .file_name()
            .unwrap()
            .to_str()
            .unwrap();
        assert!(
            shipped.starts_with(&format!(
                "# Derived by `tiltlab propeller convert` from {file}; (rpm, J, CT, CP) unchanged."
            )),
            "{}",
            e.csv_path
        );
        // The source file's title line carries the name the id is made of.
        let title = std::str::from_utf8(&source)
            .unwrap()
            .lines()
            .next()
            .unwrap();
        assert_eq!(title.split_whitespace().next(), Some(e.name));
        assert_eq!(e.id, format!("apc-{}", e.name.to_lowercase()));
        // Diameter: the name's inches.
        let inches: f64 = e.name.split('x').next().unwrap().parse().unwrap();
        assert_eq!(inches, e.diameter_in);
        assert!((e.diameter_m - inches * 0.0254).abs() < 1e-15, "{}", e.id);
        assert_eq!(p.diameter_m, e.diameter_m);
        assert_eq!(p.name, e.id);
    }
}

#[test]
fn the_library_holds_the_blocks_apc_lists_and_skips_rows_of_v_and_j_only() {
    let blocks = |id: &str| match propeller_library::get(id).unwrap().kind {
        PropellerKind::Table(t) => t.blocks.clone(),
        PropellerKind::Constant { .. } => panic!("table expected"),
    };
    // SOURCES.md: rpm blocks per file, every 1000 rpm.
    for (id, n) in [
        ("apc-10x4.5mr", 22),
        ("apc-10x4.7sf", 23),
        ("apc-13x6.5e", 18),
        ("apc-5x4.5e", 38),
        ("apc-5x4.6e", 30),
        ("apc-7x4e", 29),
    ] {
        let b = blocks(id);
        assert_eq!(b.len(), n, "{id}");
        assert_eq!(b[0].rpm, 1000.0);
        assert_eq!(b[n - 1].rpm, 1000.0 * n as f64);
    }
    // PER3_5x46E.dat has only V and J at J = 0 for 28000 and 29000 rpm: those
    // blocks start past J = 0; the 27000 rpm block starts at J = 0.
    let b = blocks("apc-5x4.6e");
    assert_eq!(b[26].j[0], 0.0);
    assert!(b[27].j[0] > 0.0 && b[28].j[0] > 0.0);
}

fn scenario_with(propeller: &str) -> Result<tiltlab::physics::Scenario, String> {
    let text = include_str!("../../scenarios/issue_example.toml")
        .replace("diameter_m = 0.2286\nct = 0.115\ncp = 0.045", propeller);
    assert!(text.contains(propeller));
    ScenarioFile::from_toml(&text)
        .and_then(|f| f.to_scenario(None))
        .map_err(|e| e.to_string())
}

#[test]
fn scenarios_name_library_tables_with_their_diameter_by_default() {
    let sc = scenario_with("data = \"apc-10x4.7sf\"").unwrap();
    let p = &sc.vehicle.motors[0].propeller;
    assert_eq!(p.name, "apc-10x4.7sf");
    assert_eq!(p.diameter_m, 0.254);
    let sc = scenario_with("data = \"apc-5x4.5e\"\ndiameter_m = 0.13").unwrap();
    assert_eq!(sc.vehicle.motors[3].propeller.diameter_m, 0.13);
    // Written back, the id (and only a diameter of its own) comes back.
    let back = ScenarioFile::from_scenario(&sc).to_toml();
    assert!(back.contains("data = \"apc-5x4.5e\""), "{back}");
    let again = ScenarioFile::from_toml(&back)
        .unwrap()
        .to_scenario(None)
        .unwrap();
    assert_eq!(again.vehicle, sc.vehicle);
    let sc = scenario_with("data = \"apc-13x6.5e\"").unwrap();
    let back = ScenarioFile::from_scenario(&sc).to_toml();
    assert!(!back.contains("diameter_m"), "{back}");
    // The presets' table still loads under its old key.
    let sc = scenario_with("data = \"apc-9x4.5mr\"").unwrap();
    assert_eq!(sc.vehicle.motors[0].propeller.diameter_m, 0.2286);
}

#[test]
fn an_unknown_table_is_refused_by_name_listing_the_known_ones() {
    let e = scenario_with("data = \"apc-10x4.7\"").unwrap_err();
    assert!(e.contains("propeller.data"), "{e}");
    assert!(e.contains("`apc-10x4.7`"), "{e}");
    for id in propeller_library::ids() {
        assert!(e.contains(&format!("`{id}`")), "{e} lacks {id}");
    }
    let e = propeller_library::parse("apc-1x1", "rpm,j,ct,cp\n1000,0,0.1,0.05\n").unwrap_err();
    assert!(e.to_string().contains("unknown propeller table `apc-1x1`"));
}

#[test]
fn a_corrupt_table_is_refused_with_its_file_and_line() {
    let e = ENTRIES.iter().find(|e| e.id == "apc-10x4.7sf").unwrap();
    let good = std::fs::read_to_string(repo(e.csv_path)).unwrap();
    // Line 10 of the file: replace its CT with text.
    let mut lines: Vec<String> = good.lines().map(str::to_owned).collect();
    let cells: Vec<&str> = lines[9].split(',').collect();
    lines[9] = format!("{},{},oops,{}", cells[0], cells[1], cells[3]);
    let err = propeller_library::parse(e.id, &lines.join("\n")).unwrap_err();
    assert_eq!(err.file.as_deref(), Some(e.csv_path));
    assert_eq!(err.line, Some(10), "{err}");
    assert!(err.to_string().contains("oops"), "{err}");
    // Rows swapped: the same table.
    let mut lines: Vec<String> = good.lines().map(str::to_owned).collect();
    lines.swap(9, 10);
    assert_eq!(
        propeller_library::parse(e.id, &lines.join("\n")).unwrap(),
        propeller_library::parse(e.id, &good).unwrap(),
        "rows may come in any order"
    );
    let err = propeller_library::parse(e.id, "rpm,j,ct\n1000,0,0.1\n").unwrap_err();
    assert_eq!((err.file.as_deref(), err.line), (Some(e.csv_path), Some(1)));
    // A table registered from fetched text is the one scenario files then get.
    let p = propeller_library::register(e.id, &good).unwrap();
    assert_eq!(propeller_library::get(e.id).unwrap(), p);
}

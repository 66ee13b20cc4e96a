//! The APC PER3 reader against the file itself, the shipped table against
//! the PER3 file, and the interpolation rules of MODEL.md.

use tiltlab::formats::per3::parse_per3;
use tiltlab::formats::propeller_csv::APC_9X45MR_CSV;
use tiltlab::physics::propeller::{PropellerKind, PropellerTable};

const PER3: &[u8] = include_bytes!("../../assets/propellers/source/APC_PER3_9x45MR_v2022.dat");

fn table() -> PropellerTable {
    parse_per3(PER3, "APC_PER3_9x45MR_v2022.dat").unwrap()
}

#[test]
fn per3_blocks_and_rows_match_the_file() {
    let t = table();
    let rpms: Vec<f64> = t.blocks.iter().map(|b| b.rpm).collect();
    let want: Vec<f64> = (1..=23).map(|k| k as f64 * 1000.0).collect();
    assert_eq!(rpms, want);
    // Rows per block as counted in the file (full 15-column rows).
    let rows: Vec<usize> = t.blocks.iter().map(|b| b.j.len()).collect();
    assert_eq!(
        rows,
        vec![
            30, 30, 29, 29, 30, 30, 30, 29, 29, 30, 29, 30, 30, 30, 30, 30, 30, 30, 30, 30, 29, 30,
            29
        ]
    );
}

#[test]
fn per3_values_match_rows_of_the_file() {
    let t = table();
    let b1000 = &t.blocks[0];
    // "0.00 0.0000 0.0000 0.1140 0.0543 ..." (first row of PROP RPM = 1000)
    assert_eq!(
        (b1000.j[0], b1000.ct[0], b1000.cp[0]),
        (0.0, 0.1140, 0.0543)
    );
    // "0.37 0.0432 0.0873 0.1101 0.0545 ..."
    assert_eq!(
        (b1000.j[2], b1000.ct[2], b1000.cp[2]),
        (0.0432, 0.1101, 0.0545)
    );
    // "5.34 0.6264 0.0078 0.0004 0.0295 ..." (last row)
    let k = b1000.j.len() - 1;
    assert_eq!(
        (b1000.j[k], b1000.ct[k], b1000.cp[k]),
        (0.6264, 0.0004, 0.0295)
    );
    let b6000 = &t.blocks[5];
    assert_eq!(
        (b6000.rpm, b6000.ct[0], b6000.cp[0]),
        (6000.0, 0.1152, 0.0447)
    );
    let b23000 = &t.blocks[22];
    assert_eq!(
        (b23000.rpm, b23000.ct[0], b23000.cp[0]),
        (23000.0, 0.1258, 0.0483)
    );
    assert_eq!(*b23000.j.last().unwrap(), 0.6236);
}

#[test]
fn shipped_table_equals_the_per3_file_value_for_value() {
    let shipped = tiltlab::formats::propeller_csv::read(APC_9X45MR_CSV, "shipped").unwrap();
    assert_eq!(shipped, table());
    assert!(
        APC_9X45MR_CSV.contains("APC_PER3_9x45MR_v2022.dat"),
        "the shipped table names its source"
    );
}

#[test]
fn interpolation_is_exact_at_nodes_linear_between_and_holds_the_edges() {
    let p = tiltlab::formats::propeller_csv::apc_9x45mr();
    let PropellerKind::Table(t) = &p.kind else {
        panic!("table expected")
    };
    let b = &t.blocks[5]; // 6000 rpm
    let c = p.coefficients(b.j[3], 6000.0);
    assert_eq!((c.ct, c.cp, c.below_data), (b.ct[3], b.cp[3], false));
    // Midway in J at a tabulated rpm: the mean of the two rows.
    let c = p.coefficients(0.5 * (b.j[3] + b.j[4]), 6000.0);
    assert!((c.ct - 0.5 * (b.ct[3] + b.ct[4])).abs() < 1e-15);
    // Midway in rpm at J = 0: the mean of the two blocks' static values.
    let c = p.coefficients(0.0, 6500.0);
    assert!((c.ct - 0.5 * (0.1152 + 0.1155)).abs() < 1e-15);
    assert!((c.cp - 0.5 * (0.0447 + 0.0443)).abs() < 1e-15);
    // J below the data: the J = 0 values, flagged.
    let c = p.coefficients(-0.2, 6000.0);
    assert_eq!((c.ct, c.cp, c.below_data), (0.1152, 0.0447, true));
    // J above the last row: the last row.
    let c = p.coefficients(5.0, 6000.0);
    assert_eq!((c.ct, c.cp), (*b.ct.last().unwrap(), *b.cp.last().unwrap()));
    // rpm outside the table: the nearest tabulated rpm.
    assert_eq!(p.coefficients(0.0, 100.0).ct, 0.1140);
    assert_eq!(p.coefficients(0.0, 90000.0).ct, 0.1258);
}

fn err_of(bytes: &[u8]) -> String {
    match parse_per3(bytes, "bad.dat") {
        Err(e) if e.file.is_some() && e.line.is_some() => e.to_string(),
        Ok(t) => panic!(
            "expected a data error, got a table of {} blocks",
            t.blocks.len()
        ),
        Err(other) => panic!("expected a data error, got {other}"),
    }
}

#[test]
fn corrupt_per3_files_are_rejected_with_the_line() {
    let text = std::str::from_utf8(PER3).unwrap();
    // Truncated: only the title lines.
    let head: String = text.lines().take(12).collect::<Vec<_>>().join("\n");
    assert!(err_of(head.as_bytes()).contains("no rpm blocks"));
    // A NaN coefficient.
    let nan = text.replacen("0.1140", "NaN", 1);
    let e = err_of(nan.as_bytes());
    assert!(e.contains("line 24") && e.contains("Ct"), "{e}");
    // A row cut short.
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    lines[24] = lines[24]
        .split_whitespace()
        .take(3)
        .collect::<Vec<_>>()
        .join(" ");
    let cut = lines.join("\n");
    let e = err_of(cut.as_bytes());
    assert!(e.contains("line 25") && e.contains("columns"), "{e}");
    // A bad rpm header.
    let e = err_of(
        text.replacen("PROP RPM =       1000", "PROP RPM =       fast", 1)
            .as_bytes(),
    );
    assert!(e.contains("line 20") && e.contains("PROP RPM"), "{e}");
    // J going backwards.
    let e = err_of(text.replacen("0.0432", "0.0100", 1).as_bytes());
    assert!(e.contains("strictly increase"), "{e}");
    // Not UTF-8.
    let mut bytes = PER3.to_vec();
    bytes[100] = 0xff;
    assert!(err_of(&bytes).contains("UTF-8"));
}

#[test]
fn eight_column_per3_files_parse_too() {
    // The 2014 layout: V J Pe Ct Cp PWR Torque Thrust.
    let text = "9x4.5MR (9x45MR.dat) 12/25/14\n\n PROP RPM = 3000\n\n V J Pe Ct Cp PWR Torque Thrust\n (mph) (Adv Ratio)\n 0.0 0.00 0.0000 0.1165 0.0477 0.006 0.128 0.219\n 0.7 0.03 0.0630 0.1153 0.0482 0.006 0.130 0.217\n\n PROP RPM = 13999\n 0.0 0.00 0.0000 0.1200 0.0500 0.1 0.1 0.1\n";
    let t = parse_per3(text.as_bytes(), "old.dat").unwrap();
    assert_eq!(t.blocks.len(), 2);
    assert_eq!(t.blocks[0].ct, vec![0.1165, 0.1153]);
    assert_eq!(t.blocks[1].rpm, 13999.0);
}

#[test]
fn csv_tables_parse_in_any_row_order_and_reject_bad_cells() {
    let t = tiltlab::formats::propeller_csv::read(
        "rpm,j,ct,cp\n2000,0.1,0.10,0.04\n1000,0,0.12,0.05\n2000,0,0.11,0.045\n",
        "t.csv",
    )
    .unwrap();
    assert_eq!(t.blocks.len(), 2);
    assert_eq!(t.blocks[1].j, vec![0.0, 0.1]);
    let e = tiltlab::formats::propeller_csv::read("rpm,j,ct,cp\n1000,0,inf,0.05\n", "t.csv")
        .unwrap_err()
        .to_string();
    assert!(e.contains("line 2") && e.contains("ct"), "{e}");
    let e = tiltlab::formats::propeller_csv::read("rpm,j,thrust\n", "t.csv")
        .unwrap_err()
        .to_string();
    assert!(e.contains("rpm,j,ct,cp"), "{e}");
    let e = tiltlab::formats::propeller_csv::read(
        "rpm,j,ct,cp\n1000,0,0.1,0.05\n1000,0,0.1,0.05\n",
        "t.csv",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("strictly increase"), "{e}");
}

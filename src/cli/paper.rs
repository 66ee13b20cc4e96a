//! `tiltlab paper`: the paper's experiments (Sections IV and V) on the three
//! presets, a CSV per run, an SVG per paper figure (Figs. 4 to 9) and metrics.

use std::collections::BTreeMap;
use std::path::Path;

use plotters::prelude::*;
use serde_json::json;
use tiltlab::physics::presets::Preset;
use tiltlab::physics::StepRecord;
use tiltlab::studies::experiments::{
    self, manoeuvre_peak_rate, Experiment, PaperRatios, PEAK_WINDOW_S,
};

use tiltlab::formats::run_csv;
use tiltlab::physics::Axis;

/// One finished run of the paper's set.
pub struct PaperRun {
    pub preset: Preset,
    pub experiment: Experiment,
    pub base_rpm: Vec<f64>,
    pub records: Vec<StepRecord>,
    pub stopped: Option<String>,
}

/// Runs every preset on every experiment with the APC table.
pub fn run_all() -> Result<Vec<PaperRun>, String> {
    let prop = tiltlab::formats::propeller_csv::apc_9x45mr();
    let mut runs = Vec::new();
    for preset in Preset::ALL {
        for experiment in Experiment::ALL {
            let (records, outcome) = experiments::run(preset, experiment, &prop)
                .map_err(|e| format!("{}-{}: {e}", preset.key(), experiment.key()))?;
            runs.push(PaperRun {
                preset,
                experiment,
                base_rpm: outcome.base_rpm,
                records,
                stopped: outcome.stopped.map(|e| e.to_string()),
            });
        }
    }
    Ok(runs)
}

fn find(runs: &[PaperRun], p: Preset, e: Experiment) -> &PaperRun {
    // run_all produces every (preset, experiment) pair.
    runs.iter()
        .find(|r| r.preset == p && r.experiment == e)
        .expect("every pair is run")
}

fn peak(runs: &[PaperRun], p: Preset, e: Experiment) -> f64 {
    manoeuvre_peak_rate(e, &find(runs, p, e).records)
}

pub fn run(out: &Path, json_out: bool) -> Result<(), String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let runs = run_all()?;
    for r in &runs {
        let path = out.join(format!("{}-{}.csv", r.preset.key(), r.experiment.key()));
        write_csv(&path, r)?;
    }
    let figures = write_figures(out, &runs)?;

    let ratios = PaperRatios::from_peaks(|p, e| peak(&runs, p, e)).entries();
    let mut peaks = BTreeMap::new();
    let mut trims = BTreeMap::new();
    for r in &runs {
        peaks.insert(
            format!("{}-{}", r.preset.key(), r.experiment.key()),
            manoeuvre_peak_rate(r.experiment, &r.records),
        );
        if r.experiment == Experiment::Hover {
            trims.insert(r.preset.key().to_owned(), r.base_rpm.clone());
        }
    }
    if json_out {
        let mut obj = serde_json::Map::new();
        for (k, v) in ratios {
            obj.insert(k.into(), json!(v));
        }
        obj.insert("peak_rate_rad_s".into(), json!(peaks));
        obj.insert("trim_rpm".into(), json!(trims));
        obj.insert("peak_window_s".into(), json!(PEAK_WINDOW_S));
        obj.insert(
            "propeller".into(),
            json!("apc-9x4.5mr (APC PER3 9x45MR v2022-0915)"),
        );
        obj.insert("figures".into(), json!(figures));
        let stopped: BTreeMap<String, String> = runs
            .iter()
            .filter_map(|r| {
                r.stopped
                    .clone()
                    .map(|m| (format!("{}-{}", r.preset.key(), r.experiment.key()), m))
            })
            .collect();
        obj.insert("stopped".into(), json!(stopped));
        outln!("{}", serde_json::Value::Object(obj));
    } else {
        outln!(
            "Paper experiments, Table 1 vehicle, APC 9x4.5MR table, from trim (outputs in {}):",
            out.display()
        );
        for (p, rpm) in &trims {
            let list: Vec<String> = rpm.iter().map(|x| format!("{x:.1}")).collect();
            outln!("  trim {p:<9} rpm M1..M4 = {}", list.join(", "));
        }
        outln!(
            "  peak |rate| about the manoeuvre axis within {PEAK_WINDOW_S} s of the input, rad/s:"
        );
        for (k, v) in &peaks {
            outln!("    {k:<22} {v:.5}");
        }
        outln!("  ratios:");
        for (k, v) in ratios {
            outln!("    {k:<34} {v:.3}");
        }
        for f in &figures {
            outln!("  figure {f}");
        }
        for r in runs.iter().filter(|r| r.stopped.is_some()) {
            outln!(
                "  stopped early: {}-{}: {}",
                r.preset.key(),
                r.experiment.key(),
                r.stopped.as_deref().unwrap_or("")
            );
        }
    }
    Ok(())
}

fn write_csv(path: &Path, r: &PaperRun) -> Result<(), String> {
    let n = r.records.first().map_or(0, |x| x.motors.len());
    let mut text = run_csv::header(n).join(",");
    text.push('\n');
    for rec in &r.records {
        run_csv::write_record(&mut text, rec);
    }
    std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
}

pub(super) type Series<'a> = (String, Vec<(f64, f64)>, RGBColor);
/// (file name, title, panels of (caption, series)).
type Figure<'a> = (&'a str, &'a str, Vec<(String, Vec<Series<'a>>)>);

pub(super) const COLOURS: [RGBColor; 4] = [
    RGBColor(214, 39, 40),
    RGBColor(31, 119, 180),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
];

fn angle_series(records: &[StepRecord]) -> Vec<Series<'static>> {
    let names = ["roll phi", "pitch theta", "yaw psi"];
    Axis::ALL
        .into_iter()
        .map(|a| {
            let pts = records
                .iter()
                .map(|r| (r.t_s, r.state.euler_rad()[a]))
                .collect();
            let k = a.index();
            (format!("{} (rad)", names[k]), pts, COLOURS[k])
        })
        .collect()
}

fn airspeed_series(records: &[StepRecord]) -> Vec<Series<'static>> {
    let n = records.first().map_or(0, |r| r.motors.len());
    (0..n)
        .map(|i| {
            let pts = records
                .iter()
                .map(|r| (r.t_s, r.motors[i].v_axial_m_s))
                .collect();
            (format!("M{} (m/s)", i + 1), pts, COLOURS[i % COLOURS.len()])
        })
        .collect()
}

/// Buckets a figure's line is decimated to ([`tiltlab::plot_lines::min_max`]:
/// two points each).
const FIGURE_BUCKETS: usize = 750;

/// Draws stacked panels of line series into one SVG.
pub(super) fn draw(
    path: &Path,
    title: &str,
    panels: &[(String, Vec<Series<'_>>)],
) -> Result<(), String> {
    let err = |e: String| format!("{}: {e}", path.display());
    let height = 40 + 260 * panels.len() as u32;
    let root = SVGBackend::new(path, (900, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
    let root = root
        .titled(title, ("sans-serif", 22))
        .map_err(|e| err(e.to_string()))?;
    let areas = root.split_evenly((panels.len(), 1));
    for ((caption, series), area) in panels.iter().zip(areas.iter()) {
        let series: Vec<Series<'_>> = series
            .iter()
            .map(|(n, pts, c)| {
                // At most about 1,500 points a line (the panel is 900 px
                // wide), each bucket's low and high kept, so no peak is lost.
                let pts: Vec<[f64; 2]> = pts.iter().map(|&(t, y)| [t, y]).collect();
                let kept = tiltlab::plot_lines::min_max(&pts, FIGURE_BUCKETS);
                (n.clone(), kept.iter().map(|p| (p[0], p[1])).collect(), *c)
            })
            .collect();
        let series = &series;
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for (_, pts, _) in series {
            for &(x, y) in pts {
                x0 = x0.min(x);
                x1 = x1.max(x);
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
        }
        if x1 <= x0 || x1.is_nan() {
            x1 = x0 + 1.0;
        }
        let pad = ((y1 - y0) * 0.08).max(1e-6);
        let mut chart = ChartBuilder::on(area)
            .caption(caption, ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))
            .map_err(|e| err(e.to_string()))?;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .draw()
            .map_err(|e| err(e.to_string()))?;
        for (name, pts, colour) in series {
            let c = *colour;
            chart
                .draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(2)))
                .map_err(|e| err(e.to_string()))?
                .label(name.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| err(e.to_string()))?;
    }
    root.present().map_err(|e| err(e.to_string()))
}

/// Figs. 4 to 9; returns the file names written.
fn write_figures(out: &Path, runs: &[PaperRun]) -> Result<Vec<String>, String> {
    use Experiment::*;
    let by_preset = |e: Experiment| -> Vec<(String, Vec<Series<'_>>)> {
        Preset::ALL
            .iter()
            .map(|&p| {
                (
                    format!("{} quadcopter", p.label()),
                    angle_series(&find(runs, p, e).records),
                )
            })
            .collect()
    };
    let vt = |e| &find(runs, Preset::VTail, e).records;
    let dh = |e| &find(runs, Preset::Dihedral, e).records;
    let figs: Vec<Figure<'_>> = vec![
        ("fig4_yaw_angles.svg", "Fig. 4: angles during the yaw input (t = 1 s, M1 M2 +1000 rpm, M3 M4 -1000 rpm, 0.06 s)", by_preset(Yaw)),
        (
            "fig5_vtail_yaw_airspeed.svg",
            "Fig. 5: airspeed along each motor axis, V-tail, yaw input",
            vec![("V-tail yaw".into(), airspeed_series(vt(Yaw)))],
        ),
        ("fig6_pitch_angles.svg", "Fig. 6: angles during the pitch input (t = 1 s, rear +50 rpm, front -50 rpm, 0.06 s)", by_preset(Pitch)),
        (
            "fig7_dihedral_airspeed.svg",
            "Fig. 7: airspeed along each motor axis, dihedral: pitch input, and 0.1 N m roll disturbance at 0.5 s",
            vec![
                ("dihedral pitch input".into(), airspeed_series(dh(Pitch))),
                ("dihedral roll disturbance".into(), airspeed_series(dh(Disturbance))),
                ("dihedral roll disturbance: angles".into(), angle_series(dh(Disturbance))),
            ],
        ),
        (
            "fig8_vtail_roll_pitch_angles.svg",
            "Fig. 8: V-tail roll input (M2 M3 +50 rpm) and pitch input (M2 M4 +50 rpm)",
            vec![
                ("V-tail roll input".into(), angle_series(vt(Roll))),
                ("V-tail pitch input".into(), angle_series(vt(Pitch))),
            ],
        ),
        (
            "fig9_vtail_roll_airspeed.svg",
            "Fig. 9: airspeed along each motor axis, V-tail, roll input",
            vec![("V-tail roll".into(), airspeed_series(vt(Roll)))],
        ),
    ];
    let mut figs = figs;
    // Beyond the paper: the V-tail pitch input with the paper's spins and with every spin reversed.
    let mut reversed = experiments::scenario(
        Preset::VTail,
        Pitch,
        &tiltlab::formats::propeller_csv::apc_9x45mr(),
    );
    for m in &mut reversed.vehicle.motors {
        m.spin = m.spin.reversed();
    }
    let (rev, _) = reversed
        .run_collect(1)
        .map_err(|e| format!("vtail-pitch, reversed spins: {e}"))?;
    let q = |r: &[StepRecord]| {
        r.iter()
            .map(|x| (x.t_s, x.state.rate_body_rad_s.y))
            .collect::<Vec<_>>()
    };
    figs.push((
        "extra_vtail_pitch_spins.svg",
        "V-tail pitch input: pitch rate q with MODEL.md spins and with every spin reversed",
        vec![(
            "q (rad/s)".into(),
            vec![
                ("MODEL.md spins (M1 M2 cw)".into(), q(vt(Pitch)), COLOURS[1]),
                ("all spins reversed".into(), q(&rev), COLOURS[0]),
            ],
        )],
    ));
    let mut names = Vec::new();
    for (file, title, panels) in figs {
        draw(&out.join(file), title, &panels)?;
        names.push(file.to_owned());
    }
    Ok(names)
}

//! `tiltlab sweep --preset`: control authority and hover power against the
//! V-tail's or the dihedral's tilt angle (one trim per angle).

use tiltlab::physics::presets::Preset;

/// Parses `START:STOP:STEP` (degrees, inclusive).
fn parse_range(text: &str) -> Result<Vec<f64>, String> {
    let parts: Vec<&str> = text.split(':').collect();
    let bad = || format!("--tilt-deg: expected START:STOP:STEP in degrees, got `{text}`");
    if parts.len() != 3 {
        return Err(bad());
    }
    let v: Vec<f64> = parts
        .iter()
        .map(|p| p.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| bad())?;
    let (a, b, step) = (v[0], v[1], v[2]);
    if !(a.is_finite() && b.is_finite() && step.is_finite() && step > 0.0 && b >= a) {
        return Err(format!(
            "--tilt-deg: need START <= STOP and STEP > 0, got `{text}`"
        ));
    }
    let n = ((b - a) / step + 1e-9).floor() as usize + 1;
    if n > 100_000 {
        return Err(format!("--tilt-deg: {n} angles; at most 100000"));
    }
    Ok((0..n).map(|k| a + k as f64 * step).collect())
}

pub fn sweep(preset: Preset, tilt: &str, max_rpm: f64, json: bool) -> Result<(), String> {
    let p = match preset {
        Preset::VTail | Preset::Dihedral => preset,
        Preset::Normal => {
            return Err(format!(
                "--preset: the sweep tilts the V-tail's or the dihedral's motors: vtail or dihedral, got `{preset}`"
            ))
        }
    };
    super::analyse::check_max_rpm(max_rpm)?;
    let tilts = parse_range(tilt)?;
    let points = tiltlab::studies::sweep::tilt_sweep(p, &tilts, max_rpm, 0);
    let mut rows = Vec::new();
    for (t, r) in tilts.iter().zip(points) {
        match r {
            Ok(pt) => rows.push(serde_json::to_value(&pt).map_err(|e| e.to_string())?),
            Err(e) => rows.push(serde_json::json!({ "tilt_deg": t, "error": e.to_string() })),
        }
    }
    if json {
        outln!("{}", serde_json::Value::Array(rows));
    } else {
        outln!(
            "{} tilt sweep (APC 9x4.5MR, motors 0..{max_rpm} rpm):",
            p.label()
        );
        outln!(
            "{:>9} {:>12} {:>12} {:>12} {:>10}  note",
            "tilt deg",
            "roll N m",
            "pitch N m",
            "yaw N m",
            "hover W"
        );
        for r in &rows {
            if let Some(e) = r.get("error") {
                outln!("{:>9.3} {e}", r["tilt_deg"].as_f64().unwrap_or(f64::NAN));
                continue;
            }
            let f = |k: &str| r[k].as_f64().unwrap_or(f64::NAN);
            let note = r["uncontrollable"]
                .as_array()
                .filter(|a| !a.is_empty())
                .map(|a| format!("uncontrollable: {a:?}"))
                .unwrap_or_default();
            outln!(
                "{:>9.3} {:>12.5} {:>12.5} {:>12.5} {:>10.2}  {note}",
                f("tilt_deg"),
                f("roll_authority_n_m"),
                f("pitch_authority_n_m"),
                f("yaw_authority_n_m"),
                f("hover_power_w")
            );
        }
    }
    Ok(())
}

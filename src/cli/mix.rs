//! `tiltlab mix`: the motor speeds that make a wanted body moment and total
//! thrust about a scenario vehicle's trim (`tiltlab::physics::mixer`).

use std::path::PathBuf;

use glam::DVec3;
use tiltlab::physics::mixer::{mix, Mix, MixRequest};

/// `tiltlab mix`'s arguments.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scenario TOML giving the vehicle and environment (its run inputs are not used).
    pub scenario: PathBuf,
    /// Wanted moment L,M,N about body x, y, z, N m (e.g. `--moment 0,0,0.05`).
    #[arg(long, allow_hyphen_values = true)]
    pub moment: String,
    /// Wanted total thrust, N (default: the hover thrust m g).
    #[arg(long, allow_hyphen_values = true)]
    pub thrust: Option<f64>,
    /// Highest motor speed, rpm (default: the scenario controller's max_rpm, else 10000).
    #[arg(long)]
    pub max_rpm: Option<f64>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// Parses `L,M,N`, naming `--moment` on error.
fn moment(text: &str) -> Result<DVec3, String> {
    let v = super::replay::list("--moment", text)?;
    match v[..] {
        [l, m, n] => Ok(DVec3::new(l, m, n)),
        _ => Err(format!(
            "--moment: expected three numbers L,M,N (N m about body x, y, z), got {} in `{text}`",
            v.len()
        )),
    }
}

/// Mixes the request; the scenario's path prefixes any model error.
pub fn compute(args: &Args) -> Result<Mix, String> {
    let moment_body_n_m = moment(&args.moment)?;
    if let Some(t) = args.thrust {
        if !(t.is_finite() && t >= 0.0) {
            return Err(format!(
                "--thrust: must be a finite number of newtons, at least 0, got {t}"
            ));
        }
    }
    let file = args.scenario.display();
    let sc = tiltlab::formats::scenario::load(&args.scenario).map_err(|e| e.to_string())?;
    let max_rpm = match args.max_rpm {
        Some(r) => super::analyse::check_max_rpm(r)?,
        None => sc
            .controller
            .as_ref()
            .map_or(tiltlab::physics::control::DEFAULT_MAX_RPM, |g| g.max_rpm),
    };
    let t = tiltlab::physics::trim::trim(&sc.vehicle, &sc.environment).map_err(|e| {
        format!("{file}: the vehicle does not trim, so there is nothing to mix about: {e}")
    })?;
    let request = MixRequest {
        moment_body_n_m,
        thrust_n: args.thrust,
        max_rpm,
    };
    mix(&sc.vehicle, &sc.environment, &t.rpm, &request).map_err(|e| {
        let text = e.to_string();
        // The request's limits are the command's flags.
        let text = text
            .strip_prefix("mix.max_rpm: ")
            .map_or(text.clone(), |rest| format!("--max-rpm {max_rpm}: {rest}"));
        format!("{file}: {text}")
    })
}

pub fn run(args: &Args) -> Result<(), String> {
    let m = compute(args)?;
    if args.json {
        let v = serde_json::json!({
            "rpm": m.rpm,
            "trim_rpm": m.trim_rpm,
            "thrust_n": m.thrust_n,
            "wanted_thrust_n": m.wanted_thrust_n,
            "saturated": m.saturated,
            "fraction": m.fraction,
            "fitted_rpm": m.fitted_rpm,
            "moment_n_m": m.moment_body_n_m.to_array(),
            "force_body_n": m.force_body_n.to_array(),
            "requested_moment_n_m": m.requested_moment_body_n_m.to_array(),
            "requested_thrust_n": m.requested_thrust_n,
            "uncontrollable": m.uncontrollable,
        });
        outln!("{v}");
        return Ok(());
    }
    let r = m.requested_moment_body_n_m;
    outln!(
        "mix about trim: L {:+.6}, M {:+.6}, N {:+.6} N m, total thrust {:.4} N",
        r.x,
        r.y,
        r.z,
        m.requested_thrust_n
    );
    outln!(
        "{:>5} {:>10} {:>10} {:>10} {:>10}  note",
        "motor",
        "trim rpm",
        "rpm",
        "thrust N",
        "wanted N"
    );
    for i in 0..m.rpm.len() {
        outln!(
            "{:>5} {:>10.1} {:>10.1} {:>10.4} {:>10.4}  {}",
            format!("M{}", i + 1),
            m.trim_rpm[i],
            m.rpm[i],
            m.thrust_n[i],
            m.wanted_thrust_n[i],
            if m.saturated[i] { "saturated" } else { "" }
        );
    }
    let g = m.moment_body_n_m;
    outln!(
        "moment these speeds give (full model at hover): L {:+.6}, M {:+.6}, N {:+.6} N m; thrust {:.4} N",
        g.x,
        g.y,
        g.z,
        -m.force_body_n.z
    );
    outln!(
        "fraction of the request that fits: {:.4}{}",
        m.fraction,
        if m.fraction < 1.0 {
            " (speeds at that fraction in --json's fitted_rpm)"
        } else {
            ""
        }
    );
    if !m.uncontrollable.is_empty() {
        let axes: Vec<String> = m.uncontrollable.iter().map(|a| a.to_string()).collect();
        outln!(
            "the motors cannot make a moment about {} on its own: that part is met only in the least-squares sense",
            axes.join(", ")
        );
    }
    Ok(())
}

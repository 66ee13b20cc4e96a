//! Many independent runs on all cores, deterministic whatever the thread count.
//!
//! Run `i` is computed by `f(i)` alone and stored at index `i` (rayon's
//! indexed `collect` keeps the order), so the result does not depend on how
//! the runs were spread over threads. On wasm32, where the browser gives no
//! threads, rayon runs every job on the calling thread.

use rayon::prelude::*;

use crate::physics::effectiveness::{authority, static_power_w};
use crate::physics::vehicle::Vehicle;
use crate::physics::Axis;

/// Maps `f` over `0..n` on `threads` threads (0 = rayon's global pool, all
/// cores), keeping the order. Where a pool of `threads` cannot be built (no
/// threads on this platform) the runs go on the calling thread.
pub fn map_indexed<T: Send>(
    n: usize,
    threads: usize,
    f: impl Fn(usize) -> T + Sync + Send,
) -> Vec<T> {
    let run = || (0..n).into_par_iter().map(&f).collect::<Vec<T>>();
    if threads == 0 || cfg!(target_arch = "wasm32") {
        return run();
    }
    match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
        Ok(pool) => pool.install(run),
        Err(_) => (0..n).map(&f).collect(),
    }
}

/// One point of a tilt sweep.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SweepPoint {
    pub tilt_deg: f64,
    pub yaw_authority_n_m: f64,
    pub pitch_authority_n_m: f64,
    pub roll_authority_n_m: f64,
    pub hover_power_w: f64,
    pub trim_rpm: Vec<f64>,
    pub rank: usize,
    pub uncontrollable: Vec<Axis>,
}

/// The preset's geometry with its characteristic tilt set to `tilt_deg`
/// (V-tail: rear axes toward each other about X_b; dihedral: every axis toward
/// the centre about both axes; normal: as dihedral).
pub fn tilted(
    preset: crate::physics::presets::Preset,
    tilt_deg: f64,
    prop: &crate::physics::Propeller,
) -> Vehicle {
    use crate::physics::presets::Preset;
    let mut v = preset.vehicle(prop);
    for (i, m) in v.motors.iter_mut().enumerate() {
        let (x, y) = (m.position_body_m.x, m.position_body_m.y);
        match preset {
            Preset::VTail => {
                if i == 1 || i == 3 {
                    m.tilt_x_rad = -y.signum() * tilt_deg.to_radians();
                }
            }
            Preset::Dihedral | Preset::Normal => {
                m.tilt_x_rad = -y.signum() * tilt_deg.to_radians();
                m.tilt_y_rad = -x.signum() * tilt_deg.to_radians();
            }
        }
    }
    v
}

/// Authority and hover power against tilt, one trim per angle.
pub fn tilt_sweep(
    preset: crate::physics::presets::Preset,
    tilts_deg: &[f64],
    max_rpm: f64,
    threads: usize,
) -> Vec<Result<SweepPoint, crate::physics::ModelError>> {
    let prop = crate::formats::propeller_csv::apc_9x45mr();
    let env = crate::physics::Environment::default();
    map_indexed(tilts_deg.len(), threads, |k| {
        let tilt_deg = tilts_deg[k];
        let v = tilted(preset, tilt_deg, &prop);
        let t = crate::physics::trim::trim(&v, &env)?;
        let a = authority(&v, env.air_density_kg_m3, &t.rpm, max_rpm);
        Ok(SweepPoint {
            tilt_deg,
            yaw_authority_n_m: a.moment_n_m.yaw,
            pitch_authority_n_m: a.moment_n_m.pitch,
            roll_authority_n_m: a.moment_n_m.roll,
            hover_power_w: static_power_w(&v, env.air_density_kg_m3, &t.rpm),
            trim_rpm: t.rpm,
            rank: a.rank,
            uncontrollable: a.uncontrollable,
        })
    })
}

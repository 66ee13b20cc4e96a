//! Many independent runs on all cores, deterministic whatever the thread count.
//!
//! Run `i` is computed by `f(i)` alone and stored at index `i` (rayon's
//! indexed `collect` keeps the order), so the result does not depend on how
//! the runs were spread over threads. On wasm32, where the browser gives no
//! threads, rayon runs every job on the calling thread.

use rayon::prelude::*;

use crate::physics::effectiveness::{authority, static_power_w};
use crate::physics::error::ModelError;
use crate::physics::run::{RunOutcome, Scenario};
use crate::physics::sim::StepRecord;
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

/// Runs flown side by side per thread by [`fly_indexed`]: enough to fill
/// the batched simulator's lanes several times over, few enough that a
/// sweep of a few dozen runs still spreads over the cores.
pub const FLY_BATCH: usize = 16;

/// Flies scenario `make(i)` for every `i` in `0..n`, [`FLY_BATCH`] at a time
/// side by side ([`Scenario::run_batch`]) on `threads` threads (0: all
/// cores), handing run `i`'s records (every step, no motor outputs) to its
/// own accumulator `init(i)` through `push`. Returns each run's accumulator
/// and outcome in order: the same, bit for bit, as flying each alone with
/// [`Scenario::run`], whatever `threads`.
pub fn fly_indexed<T: Send>(
    n: usize,
    threads: usize,
    make: impl Fn(usize) -> Scenario + Sync + Send,
    init: impl Fn(usize) -> T + Sync + Send,
    push: impl Fn(&mut T, &StepRecord) + Sync + Send,
) -> Vec<Result<(T, RunOutcome), ModelError>> {
    let chunks = n.div_ceil(FLY_BATCH);
    let per_chunk = map_indexed(chunks, threads, |c| {
        let range = c * FLY_BATCH..((c + 1) * FLY_BATCH).min(n);
        let scenarios: Vec<Scenario> = range.clone().map(&make).collect();
        let mut acc: Vec<T> = range.map(&init).collect();
        let outcomes = Scenario::run_batch(&scenarios, 1, false, |i, r| {
            push(&mut acc[i], r);
            Ok::<(), ModelError>(())
        });
        outcomes
            .into_iter()
            .zip(acc)
            .map(|(o, a)| o.map(|o| (a, o)))
            .collect::<Vec<_>>()
    });
    per_chunk.into_iter().flatten().collect()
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
) -> Vec<Result<SweepPoint, ModelError>> {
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

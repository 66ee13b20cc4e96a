//! Many scenarios flown side by side ([`Scenario::run_batch`]): each run's
//! records and outcome are those [`Scenario::run`] gives it, bit for bit.

use crate::batch::BatchSimulator;
use crate::error::ModelError;
use crate::flight::Flight;
use crate::run::{RunOutcome, Scenario};
use crate::sim::{Inputs, StepRecord};

impl Scenario {
    /// Flies `scenarios` together in a [`BatchSimulator`], handing run `i`'s
    /// every `every`-th record to `sink(i, record)` in step order (runs
    /// interleaved), and returns each run's result as [`Scenario::run`]
    /// would. With `motors` false the records carry no motor outputs (the
    /// batch then need not compute them); the states are the same either way.
    pub fn run_batch<E: From<ModelError>>(
        scenarios: &[Scenario],
        every: u64,
        motors: bool,
        mut sink: impl FnMut(usize, &StepRecord) -> Result<(), E>,
    ) -> Vec<Result<RunOutcome, E>> {
        let mut results: Vec<Option<Result<RunOutcome, E>>> =
            scenarios.iter().map(|_| None).collect();
        let mut flights = Vec::new();
        let mut sims = Vec::new();
        for (i, sc) in scenarios.iter().enumerate() {
            match Flight::start(sc, every) {
                Ok((f, sim)) => {
                    flights.push(Some((i, f)));
                    sims.push(sim);
                }
                Err(e) => results[i] = Some(Err(e.into())),
            }
        }
        let lanes = flights.len();
        let mut batch = BatchSimulator::new(sims);
        let mut inputs = vec![Inputs::default(); lanes];
        let mut left = lanes;
        let mut k = 0;
        while left > 0 {
            for (l, slot) in flights.iter_mut().enumerate() {
                let Some((i, f)) = slot else { continue };
                // The simulator is borrowed mutably only when a failure
                // changes it: the batch then writes its state in again.
                if f.failure_due(k) {
                    if let Err(e) = f.apply_failures(k, batch.sim_mut(l)) {
                        results[*i] = Some(Err(e.into()));
                        *slot = None;
                        batch.park(l);
                        left -= 1;
                        continue;
                    }
                }
                f.write_inputs(k, batch.sim(l).state(), &mut inputs[l]);
                if k == f.n_steps {
                    // The last record's outputs, as `run` finds them.
                    batch.park(l);
                    batch.sim_mut(l).evaluate(&inputs[l]);
                }
            }
            for l in batch.step(&inputs) {
                if let Some((_, f)) = &mut flights[l] {
                    f.stopped = batch.stopped(l).cloned();
                }
            }
            for (l, slot) in flights.iter_mut().enumerate() {
                let Some((i, f)) = slot else { continue };
                let i = *i;
                let mut lane_sink = |r: &StepRecord| sink(i, r);
                let recorded = if f.due(k) {
                    // The state before the step: where a stepped lane's
                    // last step started, or a last lane's own (evaluated,
                    // not stepped).
                    let sim = batch.sim(l);
                    let before = match sim.last_step_start() {
                        Some(s) if k < f.n_steps => s,
                        _ => sim.state(),
                    };
                    f.record(k, before, sim, motors, &mut lane_sink)
                } else {
                    Ok(())
                };
                let done = f.stopped.is_some() || k == f.n_steps;
                if recorded.is_err() || done {
                    if let Some((_, f)) = slot.take() {
                        results[i] = Some(recorded.map(|()| f.outcome()));
                    }
                    batch.park(l);
                    left -= 1;
                }
            }
            k += 1;
        }
        results
            .into_iter()
            .map(|r| r.unwrap_or_else(|| Err(ModelError::invalid("run", "not flown").into())))
            .collect()
    }
}

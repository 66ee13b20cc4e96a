//! Many vehicles stepped in lockstep, several side by side (SIMD across
//! vehicles; [`lanes`] says how many), each lane giving exactly the bits of
//! its own [`Simulator`].
//!
//! A batch is a list of ordinary [`Simulator`]s. Each step, every lane's
//! inputs are held by its simulator as [`Simulator::step`] holds them; then
//! the four RK4 stages run for a group of lanes at once through
//! [`crate::kernel`] (the same functions, and so the same
//! operations in the same order, as the one-vehicle step) on copies of each
//! lane's fused motor map. A lane whose map is stale (a speed or a table
//! piece changed), whose J left its piece, or whose map does not apply
//! (rotor drag on) takes that stage through its own simulator's derivative
//! instead, which also rebuilds its map; the copy is refreshed from it. The
//! step ends in each simulator's own bookkeeping (motor lag, step count,
//! divergence checks). So a lane's states, motor speeds and errors are its
//! simulator's, bit for bit (tests/physics/batch.rs).
//!
//! A group is sixteen lanes in two AVX-512 registers where the CPU has
//! AVX-512 ([`crate::lanes512`]), four in one AVX2 register where it has
//! AVX2 ([`crate::lanes256`]), else four f64 in an array, compiled for the
//! widest instructions pulp finds (SSE2, wasm SIMD): [`Instructions`].

use crate::batch_group::{Group, GroupStep, LaneStates, MAX_LANES};
use crate::dynamics::State;
use crate::error::ModelError;
use crate::lane_io::{splat_state, LaneIo};
use crate::lanes::Lanes;
use crate::sim::{Inputs, Simulator};

/// Lanes where the CPU has neither AVX-512 nor AVX2: four f64 (two SSE2
/// or wasm SIMD registers).
type Narrow = Lanes<4>;

/// How a batch steps its groups of lanes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Instructions {
    /// Sixteen lanes a group in two AVX-512 registers a number.
    Avx512,
    /// Four lanes a group in one AVX2 register a number.
    Avx2,
    /// Four lanes a group in an array of f64, compiled for the widest
    /// instructions the CPU has (SSE2 at least; wasm SIMD in the browser).
    Portable,
}

impl Instructions {
    /// Widest first.
    pub const ALL: [Self; 3] = [Self::Avx512, Self::Avx2, Self::Portable];

    /// Whether this CPU has them (found at run time).
    pub fn available(self) -> bool {
        match self {
            #[cfg(target_arch = "x86_64")]
            Self::Avx512 => pulp::x86::V4::try_new().is_some(),
            #[cfg(target_arch = "x86_64")]
            Self::Avx2 => pulp::x86::V3::try_new().is_some(),
            #[cfg(not(target_arch = "x86_64"))]
            Self::Avx512 | Self::Avx2 => false,
            Self::Portable => true,
        }
    }

    /// The fastest this CPU has: AVX-512, else AVX2, else the array.
    pub fn best() -> Self {
        Self::ALL
            .into_iter()
            .find(|i| i.available())
            .unwrap_or(Self::Portable)
    }

    /// Vehicles stepped side by side in a group.
    pub fn lanes(self) -> usize {
        match self {
            Self::Avx512 => 16,
            Self::Avx2 | Self::Portable => 4,
        }
    }
}

/// The vehicles a batch steps side by side on this CPU: 16 with AVX-512, else 4.
pub fn lanes() -> usize {
    Instructions::best().lanes()
}

/// Many simulators stepped together (see the module docs).
#[derive(Clone, Debug)]
pub struct BatchSimulator {
    sims: Vec<Simulator>,
    /// Why each lane stopped (it is no longer stepped), if it did.
    stopped: Vec<Option<ModelError>>,
    /// Lanes set aside by [`Self::park`] (not stepped).
    parked: Vec<bool>,
    kind: Kind,
}

/// The groups, in the lane type this CPU steps them in.
#[derive(Clone, Debug)]
enum Kind {
    /// Four lanes, compiled for the widest instructions this CPU has (found once).
    Narrow(Groups<Narrow>, pulp::Arch),
    /// Four lanes in an AVX2 register (the token: this CPU has them).
    #[cfg(target_arch = "x86_64")]
    Avx2(Groups<crate::lanes256::Y4>, pulp::x86::V3),
    /// Sixteen lanes in AVX-512 registers (the token: this CPU has them).
    #[cfg(target_arch = "x86_64")]
    Wide(Groups<crate::lanes512::Z16>, pulp::x86::V4),
}

/// The groups of lanes, and each group's lanes' states.
#[derive(Clone, Debug)]
struct Groups<T> {
    groups: Vec<Group<T>>,
    states: Vec<LaneStates<T>>,
}

impl<T: LaneIo> Groups<T> {
    /// `sims` grouped in order, a group holding up to `T::N` vehicles with
    /// the same motor count; `zero` is a zero of the lane type.
    fn new(sims: &[Simulator], zero: T) -> Self {
        let mut groups: Vec<Group<T>> = Vec::new();
        for (i, sim) in sims.iter().enumerate() {
            let motors = sim.vehicle().motors.len();
            match groups.last_mut() {
                Some(g) if g.len < T::N && g.motors.len() == motors => g.len += 1,
                _ => groups.push(Group::new(i, motors, zero)),
            }
        }
        let states = LaneStates {
            state: splat_state(&State::default(), zero),
            is_sims: [false; MAX_LANES],
        };
        Self {
            states: vec![states; groups.len()],
            groups,
        }
    }

    /// Lane `i`'s state may have changed: the next step writes it in again.
    fn forget(&mut self, i: usize) {
        let g = self.groups.partition_point(|g| g.first <= i) - 1;
        self.states[g].is_sims[i - self.groups[g].first] = false;
    }

    /// [`BatchSimulator::step`], each group's step run by `run` (which
    /// compiles it for the CPU's instructions); lanes that stop are pushed
    /// onto `newly`.
    fn step(
        &mut self,
        b: (&mut [Simulator], &mut [Option<ModelError>], &[bool]),
        inputs: &[Inputs],
        newly: &mut Vec<usize>,
        mut run: impl FnMut(GroupStep<'_, T>) -> u32,
    ) {
        let (sims, stopped, parked) = b;
        for (g, lanes) in self.groups.iter_mut().zip(&mut self.states) {
            let range = g.first..g.first + g.len;
            // Only the group's own lanes (a group of four is not run
            // through the sixteen lanes a group may have).
            let mut live = [false; MAX_LANES];
            let mut any = false;
            for (l, (stop, park)) in stopped[range.clone()]
                .iter()
                .zip(&parked[range.clone()])
                .enumerate()
            {
                live[l] = stop.is_none() && !park;
                any |= live[l];
            }
            if !any {
                continue;
            }
            let first = g.first;
            let failed = run(GroupStep {
                group: g,
                lanes,
                sims: &mut sims[range.clone()],
                live,
                inputs: &inputs[range.clone()],
                stopped: &mut stopped[range.clone()],
            });
            newly.extend(
                (0..T::N)
                    .filter(|l| failed & (1 << l) != 0)
                    .map(|l| first + l),
            );
        }
    }
}

impl BatchSimulator {
    /// A batch of these simulators (any number, any vehicles; lanes are
    /// grouped in order, a group holding vehicles with the same motor count).
    /// Stepped by the fastest [`Instructions`] this CPU has.
    pub fn new(sims: Vec<Simulator>) -> Self {
        Self::with_instructions(sims, Instructions::best()).unwrap_or_else(Self::portable)
    }

    /// [`Self::new`] stepped by `instructions`, or the simulators given
    /// back where this CPU does not have them (the paths of other CPUs:
    /// the tests check each this CPU has, for the same bits).
    pub fn with_instructions(
        sims: Vec<Simulator>,
        instructions: Instructions,
    ) -> Result<Self, Vec<Simulator>> {
        match instructions {
            #[cfg(target_arch = "x86_64")]
            Instructions::Avx512 => {
                if let Some(simd) = pulp::x86::V4::try_new() {
                    let groups = Groups::new(&sims, crate::lanes512::Z16::zero(simd));
                    return Ok(Self::with(sims, Kind::Wide(groups, simd)));
                }
            }
            #[cfg(target_arch = "x86_64")]
            Instructions::Avx2 => {
                if let Some(simd) = pulp::x86::V3::try_new() {
                    let groups = Groups::new(&sims, crate::lanes256::Y4::zero(simd));
                    return Ok(Self::with(sims, Kind::Avx2(groups, simd)));
                }
            }
            Instructions::Portable => return Ok(Self::portable(sims)),
            #[cfg(not(target_arch = "x86_64"))]
            _ => {}
        }
        Err(sims)
    }

    fn portable(sims: Vec<Simulator>) -> Self {
        let groups = Groups::new(&sims, Narrow::splat(0.0));
        Self::with(sims, Kind::Narrow(groups, pulp::Arch::new()))
    }

    /// The instructions this batch's groups are stepped by.
    pub fn instructions(&self) -> Instructions {
        match &self.kind {
            Kind::Narrow(..) => Instructions::Portable,
            #[cfg(target_arch = "x86_64")]
            Kind::Avx2(..) => Instructions::Avx2,
            #[cfg(target_arch = "x86_64")]
            Kind::Wide(..) => Instructions::Avx512,
        }
    }

    fn with(sims: Vec<Simulator>, kind: Kind) -> Self {
        Self {
            stopped: vec![None; sims.len()],
            parked: vec![false; sims.len()],
            sims,
            kind,
        }
    }

    /// The vehicles stepped side by side in a group (16 or 4).
    pub fn group_lanes(&self) -> usize {
        self.instructions().lanes()
    }

    pub fn len(&self) -> usize {
        self.sims.len()
    }

    pub fn is_empty(&self) -> bool {
        self.sims.is_empty()
    }

    /// Lane `i`'s simulator (its state, time, motor speeds, outputs).
    pub fn sim(&self, i: usize) -> &Simulator {
        &self.sims[i]
    }

    /// Lane `i`'s simulator, to reset it or change its vehicle; the batch
    /// notices (its copies are keyed to the simulator's own fused map).
    /// A reset lane is stepped again.
    pub fn sim_mut(&mut self, i: usize) -> &mut Simulator {
        self.stopped[i] = None;
        // Its state may change: the next step writes it into the lanes again.
        match &mut self.kind {
            Kind::Narrow(g, _) => g.forget(i),
            #[cfg(target_arch = "x86_64")]
            Kind::Avx2(g, _) => g.forget(i),
            #[cfg(target_arch = "x86_64")]
            Kind::Wide(g, _) => g.forget(i),
        }
        &mut self.sims[i]
    }

    /// Why lane `i` stopped, if it did (the error its [`Simulator::step`] returned).
    pub fn stopped(&self, i: usize) -> Option<&ModelError> {
        self.stopped[i].as_ref()
    }

    /// Sets lane `i` aside (it is not stepped until [`Self::unpark`]):
    /// a flight that has ended while others go on.
    pub fn park(&mut self, i: usize) {
        self.parked[i] = true;
    }

    pub fn unpark(&mut self, i: usize) {
        self.parked[i] = false;
    }

    pub fn into_sims(self) -> Vec<Simulator> {
        self.sims
    }

    /// One step of every lane that has not stopped and is not parked, lane `i` under
    /// `inputs[i]`, as [`Simulator::step`] would (its motor outputs at the
    /// step's start are found when asked, [`Simulator::motor_outputs`]).
    /// Returns the lanes that stopped on this step. `inputs` holds one entry per lane.
    ///
    /// # Panics
    ///
    /// If `inputs` has fewer entries than the batch has lanes.
    pub fn step(&mut self, inputs: &[Inputs]) -> Vec<usize> {
        let mut newly = Vec::new();
        let b = (&mut self.sims[..], &mut self.stopped[..], &self.parked[..]);
        match &mut self.kind {
            Kind::Narrow(g, arch) => g.step(b, inputs, &mut newly, |op| arch.dispatch(op)),
            #[cfg(target_arch = "x86_64")]
            Kind::Avx2(g, simd) => {
                g.step(b, inputs, &mut newly, |op| pulp::Simd::vectorize(*simd, op))
            }
            #[cfg(target_arch = "x86_64")]
            Kind::Wide(g, simd) => {
                g.step(b, inputs, &mut newly, |op| pulp::Simd::vectorize(*simd, op))
            }
        }
        newly
    }
}

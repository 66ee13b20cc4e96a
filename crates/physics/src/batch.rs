//! Many vehicles stepped in lockstep, [`LANES`] at a time side by side
//! (SIMD across vehicles), each lane giving exactly the bits of its own
//! [`Simulator`].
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

use crate::dynamics::State;
use crate::error::ModelError;
use crate::kernel::{self, Body, KDeriv, KState, MotorMap, MotorSum};
use crate::lanes::{Lane, Lanes, Q4, V3};
use crate::sim::{Inputs, Simulator};

/// Vehicles stepped side by side (four f64: one AVX2 register, two SSE2 or
/// wasm SIMD registers).
pub const LANES: usize = 4;

type L = Lanes<LANES>;

/// Many simulators stepped together (see the module docs).
#[derive(Clone, Debug)]
pub struct BatchSimulator {
    sims: Vec<Simulator>,
    /// Why each lane stopped (it is no longer stepped), if it did.
    stopped: Vec<Option<ModelError>>,
    /// Lanes set aside by [`Self::park`] (not stepped).
    parked: Vec<bool>,
    groups: Vec<Group>,
    /// Each group's lanes' states.
    states: Vec<LaneStates>,
    /// The widest SIMD instructions this CPU has (found once).
    arch: pulp::Arch,
}

/// Up to [`LANES`] consecutive simulators with the same number of motors.
#[derive(Clone, Debug)]
struct Group {
    first: usize,
    len: usize,
    motors: Vec<MotorMap<L>>,
    sum: MotorSum<L>,
    body: Body<L>,
    /// The id of the fused map each lane's copy was taken from (0: none).
    copied: [u64; LANES],
}

/// A group's lanes' states as the last step left them, and per lane whether
/// that is its simulator's state, bit for bit (a step leaves each live
/// lane's simulator at the state it computed; [`BatchSimulator::sim_mut`]
/// clears it), so that a step need not write it in again. Apart from
/// [`Group`], so that a step reads it in place while the group's copies
/// change (a copy of its 416 bytes was a call to `memcpy`).
#[derive(Clone, Debug)]
struct LaneStates {
    state: KState<L>,
    is_sims: [bool; LANES],
}

impl BatchSimulator {
    /// A batch of these simulators (any number, any vehicles; lanes are
    /// grouped in order, a group holding vehicles with the same motor count).
    pub fn new(sims: Vec<Simulator>) -> Self {
        let mut groups: Vec<Group> = Vec::new();
        for (i, sim) in sims.iter().enumerate() {
            let motors = sim.vehicle().motors.len();
            match groups.last_mut() {
                Some(g) if g.len < LANES && g.motors.len() == motors => g.len += 1,
                _ => groups.push(Group::new(i, motors)),
            }
        }
        Self {
            stopped: vec![None; sims.len()],
            parked: vec![false; sims.len()],
            states: vec![
                LaneStates {
                    state: splat_state(&State::default()),
                    is_sims: [false; LANES],
                };
                groups.len()
            ],
            sims,
            groups,
            arch: pulp::Arch::new(),
        }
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
        let g = self.groups.partition_point(|g| g.first <= i) - 1;
        self.states[g].is_sims[i - self.groups[g].first] = false;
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
        for (g, lanes) in self.groups.iter_mut().zip(&mut self.states) {
            let range = g.first..g.first + g.len;
            let live: [bool; LANES] = std::array::from_fn(|l| {
                let i = g.first + l;
                l < g.len && self.stopped[i].is_none() && !self.parked[i]
            });
            if !live.iter().any(|l| *l) {
                continue;
            }
            let failed = self.arch.dispatch(GroupStep {
                group: g,
                lanes,
                sims: &mut self.sims[range.clone()],
                live,
                inputs: &inputs[range.clone()],
                stopped: &mut self.stopped[range.clone()],
            });
            newly.extend(
                (0..LANES)
                    .filter(|l| failed & (1 << l) != 0)
                    .map(|l| g.first + l),
            );
        }
        newly
    }
}

/// One group's step, compiled for each instruction set pulp dispatches to
/// (AVX2 on x86-64 CPUs that have it, SSE2 otherwise; wasm SIMD in the
/// browser). None fuses a multiply and an add, so every choice gives the same bits.
struct GroupStep<'a> {
    group: &'a mut Group,
    lanes: &'a mut LaneStates,
    sims: &'a mut [Simulator],
    live: [bool; LANES],
    inputs: &'a [Inputs],
    /// The group's lanes' entries of [`BatchSimulator::stopped`].
    stopped: &'a mut [Option<ModelError>],
}

impl pulp::WithSimd for GroupStep<'_> {
    /// Bit `l` set: lane `l` stopped on this step.
    type Output = u8;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> Self::Output {
        self.group
            .step(self.lanes, self.sims, self.live, self.inputs, self.stopped)
    }
}

impl Group {
    fn new(first: usize, motors: usize) -> Self {
        let z = L::splat(0.0);
        let z3 = V3::new(z, z, z);
        Self {
            first,
            len: 1,
            motors: vec![MotorMap::zero(); motors],
            sum: MotorSum {
                force0_body_n: z3,
                moment0_body_n_m: z3,
                momentum_body: z3,
            },
            body: Body {
                inv_mass_per_kg: z,
                inertia_kg_m2: z3,
                inv_inertia: z3,
                gravity_m_s2: z,
                wind_nav_m_s: z3,
                drag_linear: z,
                drag_quadratic: z,
            },
            copied: [0; LANES],
        }
    }

    /// One step of this group's live lanes; a lane that stops gets its
    /// error in `stopped` and its bit set in the mask returned. (Errors are
    /// not returned per lane: an array of them is large, and copying it out
    /// cost more than a sixth of a step.)
    #[inline(always)]
    fn step(
        &mut self,
        lanes: &mut LaneStates,
        sims: &mut [Simulator],
        live: [bool; LANES],
        inputs: &[Inputs],
        stopped: &mut [Option<ModelError>],
    ) -> u8 {
        let mut dist_force = V3::new(L::splat(0.0), L::splat(0.0), L::splat(0.0));
        let mut dist_torque = dist_force;
        let mut dt = L::splat(1.0);
        for (l, sim) in sims.iter_mut().enumerate() {
            if !live[l] {
                // A lane not stepped (stopped or parked) holds the default
                // state, for tame arithmetic, until it is stepped again (a
                // lane past the group's simulators always does).
                if lanes.is_sims[l] {
                    put_state(&mut lanes.state, l, &KState::from(State::default()));
                    lanes.is_sims[l] = false;
                }
                continue;
            }
            sim.hold(&inputs[l]);
            if !lanes.is_sims[l] {
                put_state(&mut lanes.state, l, &KState::from(sim.state));
                lanes.is_sims[l] = true;
            }
            put3(&mut dist_force, l, sim.held.force_dist_body_n.into());
            put3(&mut dist_torque, l, sim.held.torque_dist_body_n_m.into());
            dt.0[l] = sim.dt_s();
        }
        let s0 = &lanes.state;
        let dist = (dist_force, dist_torque);
        let half = dt * L::splat(0.5);
        let mut holds = self.copies_hold(sims, live);
        // Stages 2 to 4, each at s0 advanced along the stage before it,
        // written out: not a closure (it would not share the SIMD target
        // features pulp compiles this function with, were it not inlined),
        // and not an array of stage derivatives (each stage's 416 bytes were
        // copied into it through calls to memcpy, about a seventh of a step).
        let k1 = self.stage(sims, s0, &dist, true, &mut holds);
        let k2 = self.stage_along(sims, s0, &k1, half, &dist, &mut holds);
        let k3 = self.stage_along(sims, s0, &k2, half, &dist, &mut holds);
        let k4 = self.stage_along(sims, s0, &k3, dt, &dist, &mut holds);
        let sixth = dt.div(L::splat(6.0));
        let s = kernel::rk4_sum(s0, [&k1, &k2, &k3, &k4], sixth);
        let ok = kernel::within_limits(&s);
        // Each live lane's simulator is left at its lane of `s` below. Field
        // by field: each is copied inline, the whole would be a `memcpy`.
        let kept = &mut lanes.state;
        kept.position_nav_m = s.position_nav_m;
        kept.velocity_nav_m_s = s.velocity_nav_m_s;
        kept.nav_from_body = s.nav_from_body;
        kept.rate_body_rad_s = s.rate_body_rad_s;
        let mut failed = 0;
        for (l, (sim, stop)) in sims.iter_mut().zip(stopped).enumerate() {
            if !live[l] {
                continue;
            }
            sim.advance_to(State::from(lane_state(&s, l)), &inputs[l]);
            // A lane that passed side by side passes its own check (see
            // `within_limits`); any other runs it, for its message.
            if ok[l] == 0 {
                if let Err(e) = sim.check() {
                    *stop = Some(e);
                    failed |= 1 << l;
                }
            }
        }
        failed
    }

    /// Per lane: `None` if not live, else whether its copy of its
    /// simulator's fused map is current (the map applies, is up to date, and
    /// is the one copied). Found once a step: only the first stage's
    /// per-lane derivative changes a simulator's map (and then
    /// [`Self::stage`] copies it and updates this).
    #[inline(always)]
    fn copies_hold(&self, sims: &[Simulator], live: [bool; LANES]) -> [Option<bool>; LANES] {
        std::array::from_fn(|l| {
            let sim = sims.get(l).filter(|_| live[l])?;
            Some(self.copy_holds(l, sim))
        })
    }

    /// Whether lane `l`'s copy is of `sim`'s fused map as it stands, and the map applies.
    #[inline(always)]
    fn copy_holds(&self, l: usize, sim: &Simulator) -> bool {
        let fused = &sim.held.fused;
        fused.usable && self.copied[l] == fused.id && sim.held.fused_current
    }

    /// One RK4 stage's derivative at `s` for every live lane (`holds`, see
    /// [`Self::copies_hold`]): side by side where a lane's copied map holds,
    /// else by its own simulator (`first`: the step's first stage, which
    /// updates a simulator's table pieces and map).
    #[inline(always)]
    fn stage(
        &mut self,
        sims: &mut [Simulator],
        s: &KState<L>,
        dist: &(V3<L>, V3<L>),
        first: bool,
        holds: &mut [Option<bool>; LANES],
    ) -> KDeriv<L> {
        let (body_from_nav, air) = kernel::body_air(s, self.body.wind_nav_m_s);
        let (f, m, inside) =
            kernel::fused_wrench_unrolled(&self.sum, &self.motors, air, s.rate_body_rad_s);
        let (mut d, _) =
            kernel::rigid_body(s, &self.body, &body_from_nav, air, f + dist.0, m + dist.1);
        // Mostly every live lane's copy holds and its J are on their pieces:
        // then no lane needs its own simulator (one test, not one a lane).
        let mut any = false;
        for (h, m) in holds.iter().zip(inside) {
            any |= h.is_some_and(|copy_holds| !copy_holds || m == 0);
        }
        if !any {
            return d;
        }
        for (l, sim) in sims.iter_mut().enumerate() {
            let Some(copy_holds) = holds[l] else {
                continue;
            };
            if inside[l] != 0 && copy_holds {
                continue;
            }
            let state = State::from(lane_state(s, l));
            let dl = if first {
                sim.model.derivative_first(&state, &mut sim.held)
            } else {
                sim.model.derivative_quiet(&state, &sim.held)
            };
            put_deriv(&mut d, l, &KDeriv::from(dl));
            if first {
                let fused = &sim.held.fused;
                if sim.held.fused_current && fused.usable && self.copied[l] != fused.id {
                    self.copy_lane(l, sim);
                }
                holds[l] = Some(self.copy_holds(l, sim));
            }
        }
        d
    }

    /// An inner stage's derivative: [`Self::stage`] at `s0` advanced by `h`
    /// along the stage before it, `k`.
    #[inline(always)]
    fn stage_along(
        &mut self,
        sims: &mut [Simulator],
        s0: &KState<L>,
        k: &KDeriv<L>,
        h: L,
        dist: &(V3<L>, V3<L>),
        holds: &mut [Option<bool>; LANES],
    ) -> KDeriv<L> {
        self.stage(sims, &kernel::advanced(s0, k, h), dist, false, holds)
    }

    /// Copies lane `l`'s simulator's fused map and body constants into the group.
    fn copy_lane(&mut self, l: usize, sim: &Simulator) {
        let fused = &sim.held.fused;
        for (dst, src) in self.motors.iter_mut().zip(&fused.motors) {
            dst.put_lane(l, src);
        }
        put3(&mut self.sum.force0_body_n, l, fused.sum.force0_body_n);
        put3(
            &mut self.sum.moment0_body_n_m,
            l,
            fused.sum.moment0_body_n_m,
        );
        put3(&mut self.sum.momentum_body, l, fused.sum.momentum_body);
        let b = &sim.model.body;
        self.body.inv_mass_per_kg.0[l] = b.inv_mass_per_kg;
        put3(&mut self.body.inertia_kg_m2, l, b.inertia_kg_m2);
        put3(&mut self.body.inv_inertia, l, b.inv_inertia);
        self.body.gravity_m_s2.0[l] = b.gravity_m_s2;
        put3(&mut self.body.wind_nav_m_s, l, b.wind_nav_m_s);
        self.body.drag_linear.0[l] = b.drag_linear;
        self.body.drag_quadratic.0[l] = b.drag_quadratic;
        self.copied[l] = fused.id;
    }
}

fn put3(dst: &mut V3<L>, l: usize, v: V3<f64>) {
    dst.x.0[l] = v.x;
    dst.y.0[l] = v.y;
    dst.z.0[l] = v.z;
}

fn get3(v: &V3<L>, l: usize) -> V3<f64> {
    V3::new(v.x.0[l], v.y.0[l], v.z.0[l])
}

fn put4(dst: &mut Q4<L>, l: usize, q: Q4<f64>) {
    dst.x.0[l] = q.x;
    dst.y.0[l] = q.y;
    dst.z.0[l] = q.z;
    dst.w.0[l] = q.w;
}

fn get4(q: &Q4<L>, l: usize) -> Q4<f64> {
    Q4 {
        x: q.x.0[l],
        y: q.y.0[l],
        z: q.z.0[l],
        w: q.w.0[l],
    }
}

fn splat_state(s: &State) -> KState<L> {
    let v = |v: glam::DVec3| V3::splat(v);
    let q = s.nav_from_body;
    KState {
        position_nav_m: v(s.position_nav_m),
        velocity_nav_m_s: v(s.velocity_nav_m_s),
        nav_from_body: Q4 {
            x: L::splat(q.x),
            y: L::splat(q.y),
            z: L::splat(q.z),
            w: L::splat(q.w),
        },
        rate_body_rad_s: v(s.rate_body_rad_s),
    }
}

fn put_state(dst: &mut KState<L>, l: usize, s: &KState<f64>) {
    put3(&mut dst.position_nav_m, l, s.position_nav_m);
    put3(&mut dst.velocity_nav_m_s, l, s.velocity_nav_m_s);
    put4(&mut dst.nav_from_body, l, s.nav_from_body);
    put3(&mut dst.rate_body_rad_s, l, s.rate_body_rad_s);
}

fn lane_state(s: &KState<L>, l: usize) -> KState<f64> {
    KState {
        position_nav_m: get3(&s.position_nav_m, l),
        velocity_nav_m_s: get3(&s.velocity_nav_m_s, l),
        nav_from_body: get4(&s.nav_from_body, l),
        rate_body_rad_s: get3(&s.rate_body_rad_s, l),
    }
}

fn put_deriv(dst: &mut KDeriv<L>, l: usize, d: &KDeriv<f64>) {
    put3(&mut dst.d_position, l, d.d_position);
    put3(&mut dst.d_velocity, l, d.d_velocity);
    put4(&mut dst.d_attitude, l, d.d_attitude);
    put3(&mut dst.d_rate, l, d.d_rate);
}

//! A group of the batch's lanes and its step (see [`crate::batch`]).

use glam::DVec3;

use crate::dynamics::State;
use crate::error::ModelError;
use crate::kernel::{self, Body, KDeriv, KState, MotorMap, MotorSum};
use crate::lane_io::{lane_state, put3, put_deriv, put_state, LaneIo};
use crate::lanes::V3;
use crate::sim::{Inputs, Simulator};

/// The most lanes a group has.
pub(crate) const MAX_LANES: usize = 16;

/// Up to `T::N` consecutive simulators with the same number of motors.
#[derive(Clone, Debug)]
pub(crate) struct Group<T> {
    pub(crate) first: usize,
    pub(crate) len: usize,
    pub(crate) motors: Vec<MotorMap<T>>,
    sum: MotorSum<T>,
    body: Body<T>,
    /// The id of the fused map each lane's copy was taken from (0: none).
    copied: [u64; MAX_LANES],
}

/// Bits of a group's lanes (bit `l` for lane `l`): those stepped, and
/// those whose copy of its simulator's fused map holds
/// ([`Group::copies_hold`]).
#[derive(Clone, Copy, Debug)]
struct Copies {
    live: u32,
    current: u32,
}

/// A group's lanes' states as the last step left them, and per lane whether
/// that is its simulator's state, bit for bit (a step leaves each live
/// lane's simulator at the state it computed; [`crate::BatchSimulator::sim_mut`]
/// clears it), so that a step need not write it in again. Apart from
/// [`Group`], so that a step reads it in place while the group's copies
/// change (a copy of its 416 bytes was a call to `memcpy`).
#[derive(Clone, Debug)]
pub(crate) struct LaneStates<T> {
    pub(crate) state: KState<T>,
    pub(crate) is_sims: [bool; MAX_LANES],
}

/// One group's step, compiled for each instruction set it is run with
/// (AVX-512 for sixteen lanes; for four, AVX2 on x86-64 CPUs that have it,
/// SSE2 otherwise, wasm SIMD in the browser). None fuses a multiply and an
/// add, so every choice gives the same bits.
pub(crate) struct GroupStep<'a, T> {
    pub(crate) group: &'a mut Group<T>,
    pub(crate) lanes: &'a mut LaneStates<T>,
    pub(crate) sims: &'a mut [Simulator],
    pub(crate) live: [bool; MAX_LANES],
    pub(crate) inputs: &'a [Inputs],
    /// The group's lanes' entries of `BatchSimulator`'s `stopped`.
    pub(crate) stopped: &'a mut [Option<ModelError>],
}

impl<T: LaneIo> pulp::WithSimd for GroupStep<'_, T> {
    /// Bit `l` set: lane `l` stopped on this step.
    type Output = u32;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> Self::Output {
        self.group
            .step(self.lanes, self.sims, self.live, self.inputs, self.stopped)
    }
}

impl<T: LaneIo> Group<T> {
    pub(crate) fn new(first: usize, motors: usize, z: T) -> Self {
        let z3 = V3::new(z, z, z);
        Self {
            first,
            len: 1,
            motors: vec![MotorMap::zero(z); motors],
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
            copied: [0; MAX_LANES],
        }
    }

    /// One step of this group's live lanes; a lane that stops gets its
    /// error in `stopped` and its bit set in the mask returned. (Errors are
    /// not returned per lane: an array of them is large, and copying it out
    /// cost more than a sixth of a step.)
    #[inline(always)]
    fn step(
        &mut self,
        lanes: &mut LaneStates<T>,
        sims: &mut [Simulator],
        live: [bool; MAX_LANES],
        inputs: &[Inputs],
        stopped: &mut [Option<ModelError>],
    ) -> u32 {
        let like = self.body.gravity_m_s2;
        let mut dist_force = V3::splat(DVec3::ZERO, like);
        let mut dist_torque = dist_force;
        let mut dt = like.like(1.0);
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
                put_state(&mut lanes.state, l, &KState::from(*sim.state()));
                lanes.is_sims[l] = true;
            }
            put3(&mut dist_force, l, sim.held.force_dist_body_n.into());
            put3(&mut dist_torque, l, sim.held.torque_dist_body_n_m.into());
            dt.set(l, sim.dt_s());
        }
        let s0 = &lanes.state;
        let dist = (dist_force, dist_torque);
        let half = dt * dt.like(0.5);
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
        let sixth = dt.div(dt.like(6.0));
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
            if !T::yes(ok, l) {
                if let Err(e) = sim.check() {
                    *stop = Some(e);
                    failed |= 1 << l;
                }
            }
        }
        failed
    }

    /// The live lanes, and those whose copy of its simulator's fused map
    /// is current (the map applies, is up to date, and is the one copied).
    /// Found once a step: only the first stage's per-lane derivative
    /// changes a simulator's map (and then [`Self::stage`] copies it and
    /// updates this).
    #[inline(always)]
    fn copies_hold(&self, sims: &[Simulator], live: [bool; MAX_LANES]) -> Copies {
        let mut c = Copies {
            live: 0,
            current: 0,
        };
        for (l, sim) in sims.iter().enumerate() {
            if live[l] {
                c.live |= 1 << l;
                c.current |= u32::from(self.copy_holds(l, sim)) << l;
            }
        }
        c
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
        s: &KState<T>,
        dist: &(V3<T>, V3<T>),
        first: bool,
        holds: &mut Copies,
    ) -> KDeriv<T> {
        let (body_from_nav, air) = kernel::body_air(s, self.body.wind_nav_m_s);
        let (f, m, inside) =
            kernel::fused_wrench_unrolled(&self.sum, &self.motors, air, s.rate_body_rad_s);
        let (mut d, _) =
            kernel::rigid_body(s, &self.body, &body_from_nav, air, f + dist.0, m + dist.1);
        // Mostly every live lane's copy holds and its J are on their pieces:
        // then no lane needs its own simulator (one test of bits, not one a lane).
        let mut own = holds.live & !(holds.current & T::bits(inside));
        while own != 0 {
            let l = own.trailing_zeros() as usize;
            own &= own - 1;
            let sim = &mut sims[l];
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
                let now = u32::from(self.copy_holds(l, sim)) << l;
                holds.current = (holds.current & !(1 << l)) | now;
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
        s0: &KState<T>,
        k: &KDeriv<T>,
        h: T,
        dist: &(V3<T>, V3<T>),
        holds: &mut Copies,
    ) -> KDeriv<T> {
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
        self.body.inv_mass_per_kg.set(l, b.inv_mass_per_kg);
        put3(&mut self.body.inertia_kg_m2, l, b.inertia_kg_m2);
        put3(&mut self.body.inv_inertia, l, b.inv_inertia);
        self.body.gravity_m_s2.set(l, b.gravity_m_s2);
        put3(&mut self.body.wind_nav_m_s, l, b.wind_nav_m_s);
        self.body.drag_linear.set(l, b.drag_linear);
        self.body.drag_quadratic.set(l, b.drag_quadratic);
        self.copied[l] = fused.id;
    }
}

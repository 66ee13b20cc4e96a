#!/usr/bin/env python3
"""Peer benchmark: L2F's batched RK4 stepping on one thread.

Run it through scripts/l2f_bench.sh, which installs l2f 2.0.18 into a venv
outside the repository and pins the process to one thread (OMP_NUM_THREADS=1,
taskset -c 0). L2F is not a dependency of Tiltlab.

What is measured
----------------
L2F's own default quadrotor, exactly as its Python package is compiled: the
environment in the package's l2f/environment.h (the Crazyflie model from the
rl-tools registry, float32, 100 Hz: dt = 0.01 s, N_SUBSTEPS = 1, RK4; action
history of 16, domain randomisation, disturbances and action noise all off),
set up the way its README does it (initialize_rng, initialize_environment,
sample_initial_parameters, sample_initial_state).

Batched: the `l2f.vectorN` module (N a power of two, 1 to 8192, compiled in),
whose `step` is one C++ call that loops over the N environments
(`#pragma omp parallel for`, one thread here). One vehicle-step is, per
vehicle, what rl_tools::step does in L2F 2.0.18:
  * map the action in [-1, 1] to an RPM set-point (action noise has std 0,
    so no random number is drawn);
  * one RK4 step (four evaluations of the rigid-body + rotor-thrust
    derivative; the first-order motor model, rpm -> set-point, is part of the
    integrated state, so RK4 integrates 17 variables: position, quaternion,
    velocity, body rates, 4 rpm; the whole state struct, about 440 bytes,
    most of it the 16-deep action history, is copied into k1..k4 and the
    intermediate state);
  * post-integration: quaternion normalisation, position/velocity clamps,
    rpm clamp to the action limits, last action, angular-velocity history,
    the action-history ring buffer.
It does NOT include observe(), reward(), terminated() or resets: those are
separate calls in L2F and are not made inside the timed loop. It does include
the pybind11 call per batch (argument checks on the float32 (N, 4) action
array) and converting the returned per-vehicle dt array (std::array<float, N>)
into a Python list of N floats: the API has no way to skip that, so it is
part of the per-vehicle cost (small next to the physics, but not zero).

States ping-pong between two VectorState objects (step a -> b, then b -> a),
so no extra copy of the state is timed (the README's `state.assign(next)`
would add a memcpy of the whole batch each step). Every `--episode-steps`
steps (default 500 = L2F's EPISODE_STEP_LIMIT, 5 s of flight) the batch is
re-sampled with sample_initial_state, untimed, so the vehicles stay in a
physical regime (no controller flies them: each holds the hover action plus a
fixed per-vehicle offset of up to +-0.1, so they tumble and fall as they
would; the step's arithmetic does not depend on that).

Single: one vehicle stepped one Python call at a time through the top-level
`l2f.step(device, env, params, state, [a0, a1, a2, a3], next_state, rng)`
(the non-vector API). That figure is dominated by Python + pybind11 call
overhead (argument conversion of 7 arguments, list -> std::array), not by
the physics; it is reported as `single_steps_per_s`.

Checks: every run compares the state after the timed steps with the state
before (positions, velocities, rpm must have changed for every vehicle and be
finite), checks that every returned dt equals parameters.integration.dt, and
reads the float type from the state arrays (float32).

Output: one JSON line per run and a summary line per configuration, on stdout.
"""
import argparse
import json
import math
import os
import platform
import statistics
import sys
import time

import numpy as np

import l2f
from importlib.metadata import version as pkg_version

L2F_VERSION = pkg_version("l2f")


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def load():
    try:
        return [round(x, 2) for x in os.getloadavg()]
    except OSError:
        return None


def affinity():
    try:
        return sorted(os.sched_getaffinity(0))
    except AttributeError:
        return None


COMMON = {
    "l2f_version": L2F_VERSION,
    "model": "crazyflie (l2f default, package environment.h)",
    "integrator": "rk4",
    "float": "float32",
    "python": platform.python_version(),
    "numpy": np.__version__,
    "cpu": cpu_model(),
    "omp_num_threads": os.environ.get("OMP_NUM_THREADS"),
    "cpu_affinity": affinity(),
}


def emit(obj):
    print(json.dumps(obj), flush=True)


def dynamics_json(device):
    """L2F's nominal parameters as a dict (for hover throttle, dt, action limits)."""
    env = l2f.Environment()
    params = l2f.Parameters()
    rng = l2f.Rng()
    l2f.initialize_environment(device, env)
    l2f.initialize_rng(device, rng, 0)
    l2f.sample_initial_parameters(device, env, params, rng)
    return json.loads(l2f.parameters_to_json(device, env, params))


def hover_action(pj):
    """Normalised action in [-1, 1] that holds the model's hover throttle."""
    d = pj["dynamics"]
    lo, hi = d["action_limit"]["min"], d["action_limit"]["max"]
    # rpm set-point = (action + 1) / 2 * (hi - lo) + lo; hover rpm = lo + h * (hi - lo)
    return 2.0 * float(d["hovering_throttle_relative"]) - 1.0 if hi > lo else 0.0


def snapshot(states):
    """(N, 14) float64 array: position, linear_velocity, angular_velocity, rpm, q0."""
    rows = []
    dtypes = set()
    for s in states:
        p, v, w, r, q = s.position, s.linear_velocity, s.angular_velocity, s.rpm, s.orientation
        dtypes.update({p.dtype, v.dtype, w.dtype, r.dtype, q.dtype})
        rows.append(np.concatenate([p, v, w, r, q[:1]]).astype(np.float64))
    return np.array(rows), {str(t) for t in dtypes}


def check_changed(before, after, what):
    if not np.all(np.isfinite(after)):
        raise SystemExit(f"{what}: state not finite after stepping")
    # position (0:3), linear velocity (3:6) and rpm (9:13) must move for every vehicle
    for name, sl in (("position", slice(0, 3)), ("linear_velocity", slice(3, 6)), ("rpm", slice(9, 13))):
        moved = np.any(before[:, sl] != after[:, sl], axis=1)
        if not np.all(moved):
            raise SystemExit(f"{what}: {name} unchanged for {int((~moved).sum())} vehicle(s): no-op stepping?")


def bench_batch(n, runs, min_seconds, episode_steps, seed, offset):
    if n not in l2f.vector_selector:
        raise SystemExit(f"--batch {n}: l2f {L2F_VERSION} compiles vector modules for {sorted(l2f.vector_selector)} only")
    vec = l2f.vector_selector[n]
    device = l2f.Device()
    rng = vec.VectorRng()
    env = vec.VectorEnvironment()
    params = vec.VectorParameters()
    a = vec.VectorState()
    b = vec.VectorState()
    vec.initialize_rng(device, rng, seed)
    vec.initialize_environment(device, env)
    vec.sample_initial_parameters(device, env, params, rng)
    vec.sample_initial_state(device, env, params, a, rng)
    assert env.N_ENVIRONMENTS == n and env.ACTION_DIM == 4

    pj = dynamics_json(device)
    dt_nominal = float(pj["integration"]["dt"])
    gen = np.random.default_rng(seed)
    action = np.clip(hover_action(pj) + gen.uniform(-offset, offset, size=(n, 4)), -1, 1).astype(np.float32)
    action = np.ascontiguousarray(action)
    episode_steps += episode_steps % 2  # ping-pong: even, so the batch ends in `a`

    # warm-up (untimed) and the dt / float checks
    dts = vec.step(device, env, params, a, action, b, rng)
    dts = vec.step(device, env, params, b, action, a, rng)
    if len(dts) != n or any(d != dts[0] for d in dts):
        raise SystemExit("dt differs between vehicles")
    dt = float(dts[0])
    if not math.isclose(dt, dt_nominal, rel_tol=1e-6):
        raise SystemExit(f"returned dt {dt} != parameters' integration dt {dt_nominal}")

    # warm-up: one untimed episode
    for _ in range(episode_steps // 2):
        vec.step(device, env, params, a, action, b, rng)
        vec.step(device, env, params, b, action, a, rng)

    results = []
    float_types = set()
    for run in range(runs):
        elapsed = 0.0
        chunks = 0
        while elapsed < min_seconds:  # whole episodes until the timed time passes min_seconds
            c = chunks
            chunks += 1
            vec.sample_initial_state(device, env, params, a, rng)
            if c == 0:
                before, ft = snapshot(a.states)
                float_types |= ft
            step = vec.step
            t0 = time.perf_counter()
            for _ in range(episode_steps // 2):
                step(device, env, params, a, action, b, rng)
                step(device, env, params, b, action, a, rng)
            elapsed += time.perf_counter() - t0
            if c == 0:
                after, ft = snapshot(a.states)
                float_types |= ft
                check_changed(before, after, f"batch {n} run {run}")
        vehicle_steps = n * episode_steps * chunks
        rate = vehicle_steps / elapsed
        r = dict(COMMON, mode="batch", batch=n, run=run, dt_s=dt,
                 steps_per_vehicle=episode_steps * chunks, calls=episode_steps * chunks,
                 vehicle_steps=vehicle_steps, seconds=round(elapsed, 4),
                 vehicle_steps_per_s=round(rate, 1), ns_per_vehicle_step=round(1e9 / rate, 2),
                 us_per_call=round(1e6 * elapsed / (episode_steps * chunks), 3),
                 float_types=sorted(float_types), state_changed=True, loadavg=load())
        emit(r)
        results.append(rate)
    if float_types != {"float32"}:
        raise SystemExit(f"unexpected float types {float_types}")
    # Not part of the figure above, only a guide to how much of it is the API's
    # returned dt list: time the same kind of conversion (N C floats -> a list
    # of N Python floats) with numpy's tolist().
    dts_arr = np.full(n, dt, dtype=np.float32)
    reps = max(1, 200_000 // n)
    t0 = time.perf_counter()
    for _ in range(reps):
        dts_arr.tolist()
    list_ns = 1e9 * (time.perf_counter() - t0) / (reps * n)
    med = statistics.median(results)
    emit(dict(COMMON, summary=True, mode="batch", batch=n, runs=runs, dt_s=dt,
              est_dt_list_ns_per_vehicle=round(list_ns, 2),
              vehicle_steps_per_s=round(med, 1), ns_per_vehicle_step=round(1e9 / med, 2),
              vehicle_steps_per_s_min=round(min(results), 1), vehicle_steps_per_s_max=round(max(results), 1),
              statistic="median of runs", loadavg=load()))
    return med


def bench_single(runs, min_seconds, seed, offset):
    device = l2f.Device()
    env = l2f.Environment()
    params = l2f.Parameters()
    rng = l2f.Rng()
    a = l2f.State()
    b = l2f.State()
    l2f.initialize_environment(device, env)
    l2f.initialize_rng(device, rng, seed)
    l2f.sample_initial_parameters(device, env, params, rng)
    l2f.sample_initial_state(device, env, params, a, rng)
    pj = json.loads(l2f.parameters_to_json(device, env, params))
    gen = np.random.default_rng(seed)
    action = [float(x) for x in np.clip(hover_action(pj) + gen.uniform(-offset, offset, size=4), -1, 1).astype(np.float32)]
    step = l2f.step
    dt = float(step(device, env, params, a, action, b, rng))
    episode_steps = 500
    for _ in range(episode_steps // 2):  # warm-up
        step(device, env, params, a, action, b, rng)
        step(device, env, params, b, action, a, rng)
    results = []
    for run in range(runs):
        elapsed = 0.0
        chunks = 0
        while elapsed < min_seconds:
            c = chunks
            chunks += 1
            l2f.sample_initial_state(device, env, params, a, rng)
            if c == 0:
                before, ft = snapshot([a])
            t0 = time.perf_counter()
            for _ in range(episode_steps // 2):
                step(device, env, params, a, action, b, rng)
                step(device, env, params, b, action, a, rng)
            elapsed += time.perf_counter() - t0
            if c == 0:
                after, ft2 = snapshot([a])
                check_changed(before, after, f"single run {run}")
        steps = episode_steps * chunks
        rate = steps / elapsed
        emit(dict(COMMON, mode="single", batch=1, run=run, dt_s=dt, steps=steps, seconds=round(elapsed, 4),
                  single_steps_per_s=round(rate, 1), ns_per_step=round(1e9 / rate, 2),
                  float_types=sorted(ft | ft2), state_changed=True,
                  note="top-level l2f.step, one Python call per vehicle-step: includes Python + pybind11 call overhead",
                  loadavg=load()))
        results.append(rate)
    med = statistics.median(results)
    emit(dict(COMMON, summary=True, mode="single", batch=1, runs=runs, dt_s=dt,
              single_steps_per_s=round(med, 1), ns_per_step=round(1e9 / med, 2),
              single_steps_per_s_min=round(min(results), 1), single_steps_per_s_max=round(max(results), 1),
              statistic="median of runs", loadavg=load()))
    return med


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--batch", default="64,1024,8192",
                    help="comma-separated batch sizes (powers of two, 1..8192); default 64,1024,8192")
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--min-seconds", type=float, default=2.0, help="timed seconds per run, at least")
    ap.add_argument("--episode-steps", type=int, default=500, help="steps between (untimed) re-samples of the initial state")
    ap.add_argument("--offset", type=float, default=0.1, help="per-vehicle constant action offset around hover, +-")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--no-single", action="store_true", help="skip the one-vehicle-per-call figure")
    args = ap.parse_args()
    if L2F_VERSION != "2.0.18":
        print(f"warning: l2f {L2F_VERSION}, this benchmark was written for 2.0.18", file=sys.stderr)
    if os.environ.get("OMP_NUM_THREADS") != "1":
        print("warning: OMP_NUM_THREADS is not 1: L2F's batched step may use several threads", file=sys.stderr)
    for n in [int(x) for x in args.batch.split(",") if x]:
        bench_batch(n, args.runs, args.min_seconds, args.episode_steps, args.seed, args.offset)
    if not args.no_single:
        bench_single(args.runs, args.min_seconds, args.seed, args.offset)


if __name__ == "__main__":
    main()

#!/usr/bin/env bash
# Tiltlab's whole test suite, from a fresh clone: rustfmt and clippy, set-up,
# native tests (physics, CLI, headless rendering, UI), the physics with the
# viewer off, the web build and the browser tests in headless Chromium.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
stamp() { echo "== [$(( $(date +%s) - start )) s] $*"; }

stamp "cargo fmt --check"
cargo fmt --all -- --check

stamp "setup"
bash scripts/setup.sh

# The web build runs beside clippy and the native tests. Its last part (the
# wasm module under fat LTO, one codegen unit) keeps one core busy for
# minutes, as do the native links and the tests' own single-threaded runs:
# side by side the two cores stay busy (on 2 cores the fresh-clone run took
# 56 minutes one after the other). It builds into target-wasm/ and dist/,
# the native steps into target/, so their cargo locks do not meet; its
# output goes to target/web-build.log and is shown when it is waited for.
stamp "web build (cargo xtask web), in the background"
cargo build --quiet --release --package xtask
mkdir -p target
target/release/xtask web > target/web-build.log 2>&1 &
web_pid=$!
# A failing step below ends the script: the web build goes with it.
trap 'kill $web_pid 2>/dev/null || true' EXIT

# Clippy before the tests: it fails in seconds where the tests take minutes,
# and it costs the same either way (clippy checks, the tests build: they share
# no artifacts, so neither order saves the other work).
stamp "cargo clippy (workspace, all targets, -D warnings)"
cargo clippy --workspace --all-targets -- -D warnings

stamp "cargo clippy --no-default-features (-D warnings)"
cargo clippy --all-targets --no-default-features -- -D warnings

# Tiltlab and its physics crate (crates/physics: its own unit tests); not
# xtask, the build tool (it has no tests, and a debug build of it would
# compile wasm-bindgen's CLI support once more).
stamp "cargo test (native: physics, CLI, rendering, UI)"
cargo test --tests --package tiltlab --package tiltlab-physics

stamp "cargo test --no-default-features (physics without the viewer)"
cargo test --no-default-features --tests

stamp "waiting for the web build"
if ! wait $web_pid; then
  cat target/web-build.log
  echo "the web build failed" >&2
  exit 1
fi
trap - EXIT
tail -n 4 target/web-build.log

# The app and the control walker, once per wgpu backend: WebGL2 (Chromium's
# default here) and WebGPU (SwiftShader Vulkan; flags in tests/browser/harness.mjs).
# Every browser test on WebGL2; on WebGPU the ones whose outcome depends on
# the backend: the rendering and embedding API (app) and the 3D view's and
# moment bars' pixels (teach). The control walker, first-use, lesson and
# layout tests drive the same egui code on either backend and take most of
# the time in software rendering (the walker alone about 10 minutes), so
# they run once (CI took 31 minutes on 2 cores on 2026-12-17, 51.5 after the
# sweep, SIMD and 300-frame figures, which are now a benchmark outside CI:
# scripts/frame_bench.mjs; README).
stamp "browser tests (headless Chromium, webgl2: all)"
TILTLAB_BACKEND=webgl2 node --test --test-concurrency=1 --test-reporter=spec tests/browser/
stamp "browser tests (headless Chromium, webgpu: rendering, teach)"
TILTLAB_BACKEND=webgpu node --test --test-concurrency=1 --test-reporter=spec \
  tests/browser/app.test.mjs tests/browser/teach.test.mjs

stamp "all tests passed"

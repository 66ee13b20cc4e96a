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

# Clippy before the tests: it fails in seconds where the tests take minutes,
# and it costs the same either way (clippy checks, the tests build: they share
# no artifacts, so neither order saves the other work).
stamp "cargo clippy (workspace, all targets, -D warnings)"
cargo clippy --workspace --all-targets -- -D warnings

stamp "cargo clippy --no-default-features (-D warnings)"
cargo clippy --all-targets --no-default-features -- -D warnings

stamp "cargo test (native: physics, CLI, rendering, UI)"
cargo test --all-targets

stamp "cargo test --no-default-features (physics without the viewer)"
cargo test --no-default-features --tests

stamp "web build (cargo xtask web)"
cargo xtask web

# The app and the control walker, once per wgpu backend: WebGL2 (Chromium's
# default here) and WebGPU (SwiftShader Vulkan; flags in tests/browser/harness.mjs).
# Every browser test on WebGL2; on WebGPU the ones whose outcome depends on
# the backend: the rendering and embedding API (app) and the 3D view's and
# moment bars' pixels (teach). The control walker, first-use, lesson and
# layout tests drive the same egui code on either backend and take most of
# the time in software rendering (the walker alone about 10 minutes), so
# they run once (CI took 31 minutes on 2 cores on 2026-12-17, 51.5 after the
# sweep, SIMD and 300-frame figures; README).
stamp "browser tests (headless Chromium, webgl2: all)"
TILTLAB_BACKEND=webgl2 node --test --test-concurrency=1 --test-reporter=spec tests/browser/
stamp "browser tests (headless Chromium, webgpu: rendering, teach)"
TILTLAB_BACKEND=webgpu node --test --test-concurrency=1 --test-reporter=spec \
  tests/browser/app.test.mjs tests/browser/teach.test.mjs

stamp "all tests passed"

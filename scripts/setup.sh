#!/usr/bin/env bash
# Installs what Tiltlab's build and tests need on a fresh Debian 12 machine
# (as root): the wasm toolchain fallback, software Vulkan/GL for the headless
# rendering tests, headless Chromium for the browser tests, and the npm tools
# (playwright-core to drive Chromium, binaryen's wasm-opt). Idempotent: it only
# installs what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

need=()
for p in chromium chromium-driver mesa-vulkan-drivers libvulkan1 libegl1 libegl1-mesa libgl1-mesa-dri lld; do
  dpkg -s "$p" >/dev/null 2>&1 || need+=("$p")
done
# The wasm target: rustup's (installed here when rustup can fetch it: the same
# compiler as the native build, and the one the README's browser figures were
# taken with), else Debian's rustc-web with std sources (an older compiler:
# the page's physics runs about half as fast).
has_wasm_target() { rustup target list --installed 2>/dev/null | grep -qx wasm32-unknown-unknown; }
if command -v rustup >/dev/null 2>&1 && ! has_wasm_target; then
  echo "setup: rustup target add wasm32-unknown-unknown"
  timeout 180 rustup target add wasm32-unknown-unknown >/dev/null 2>&1 || true
fi
if ! has_wasm_target; then
  for p in rustc-web cargo-web rust-web-src; do
    dpkg -s "$p" >/dev/null 2>&1 || need+=("$p")
  done
fi
if [ ${#need[@]} -gt 0 ]; then
  if [ "$(id -u)" != 0 ]; then
    echo "setup: missing Debian packages: ${need[*]} (run as root or install them)" >&2
    exit 1
  fi
  echo "setup: apt-get install ${need[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi

if ! command -v node >/dev/null 2>&1; then
  if [ "$(id -u)" = 0 ]; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq nodejs npm >/dev/null
  else
    echo "setup: node and npm are needed for the browser tests" >&2
    exit 1
  fi
fi
if [ ! -x node_modules/.bin/wasm-opt ] || [ ! -d node_modules/playwright-core ]; then
  echo "setup: npm install (playwright-core, binaryen)"
  npm install --no-audit --no-fund --loglevel=error
fi
echo "setup: ok"

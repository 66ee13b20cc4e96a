#!/usr/bin/env bash
# Derives the app's text font from egui's Ubuntu Light (assets/fonts/source,
# copied unchanged from epaint_default_fonts 0.37.0): every glyph, the
# kerning and shaping tables (GPOS, GSUB) kept, the TrueType hinting
# instructions dropped (fpgm, prep, cvt, hdmx, VDMX and each glyph's
# program). egui hints outlines itself with skrifa's autohinter when a font
# has no instructions, so text stays hinted; the font goes from 171 kB to
# 61 kB gzipped in the web download. Needs Python 3; installs fontTools into
# a virtual environment under target/. Usage: scripts/fonts.sh
set -euo pipefail
cd "$(dirname "$0")/.."
venv=target/fonttools-venv
if [ ! -x "$venv/bin/pyftsubset" ]; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet 'fonttools==4.69.1'
fi
"$venv/bin/pyftsubset" assets/fonts/source/Ubuntu-Light.ttf \
    --unicodes='*' --glyphs='*' --layout-features='*' --notdef-outline \
    --no-hinting --name-IDs='*' --name-languages='*' --legacy-kern \
    --output-file=assets/fonts/Ubuntu-Light-unhinted.ttf
sha256sum assets/fonts/source/Ubuntu-Light.ttf assets/fonts/Ubuntu-Light-unhinted.ttf

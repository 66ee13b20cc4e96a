#!/usr/bin/env bash
# Regenerates the propeller library's CSV tables from APC's PER3 files with
# Tiltlab's own converter (values unchanged). Usage: scripts/propeller_library.sh [TILTLAB]
set -euo pipefail
cd "$(dirname "$0")/.."
tiltlab="${1:-target/release/tiltlab}"
convert() { # id source-file title
    local out="assets/propellers/apc_$1.csv" src="assets/propellers/source/$2"
    "$tiltlab" propeller convert "$src" --out "$out" --source-note "$(printf 'Source: APC Propellers %s, %s, v2022-0915, simulated 09/22/2022 (computed by APC, not measured).\nRegenerate: tiltlab propeller convert %s --out %s' "$4" "$3" "$src" "$out")"
}
convert 5x4.5e PER3_5x45E.dat 5x4.5E PER3_5x45E.dat
convert 5x4.6e PER3_5x46E.dat 5x4.6E PER3_5x46E.dat
convert 7x4e PER3_7x4E.dat 7x4E PER3_7x4E.dat
convert 8x4.5mr PER3_8x45MR.dat 8x4.5MR PER3_8x45MR.dat
convert 9x4.7sf PER3_9x47SF.dat 9x4.7SF PER3_9x47SF.dat
convert 10x4.5mr PER3_10x45MR.dat 10x4.5MR PER3_10x45MR.dat
convert 10x4.7sf PER3_10x47SF.dat 10x4.7SF PER3_10x47SF.dat
convert 11x4.5mr PER3_11x45MR.dat 11x4.5MR PER3_11x45MR.dat
convert 12x4.5mr PER3_12x45MR.dat 12x4.5MR PER3_12x45MR.dat
convert 13x4.5mr PER3_13x45MR.dat 13x4.5MR PER3_13x45MR.dat
convert 13x6.5e PER3_13x65E.dat 13x6.5E PER3_13x65E.dat
convert 9x4.5mr APC_PER3_9x45MR_v2022.dat 9x4.5MR PER3_9x45MR.dat

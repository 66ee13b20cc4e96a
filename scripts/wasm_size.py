#!/usr/bin/env python3
"""What each crate adds to the web build's wasm module.

Usage: cargo xtask web --keep-names && python3 scripts/wasm_size.py [dist/tiltlab_bg.wasm]
(then `cargo xtask web` again for the site without names). Needs twiggy
(`cargo install twiggy`). Each function's shallow size goes to the first
crate named in its demangled name that is not the standard library (so
`core::ptr::drop_in_place<wgpu_core::X>` counts for wgpu_core, a generic of
core instantiated for egui for egui); the rest to std. The gzip column is
each crate's functions compressed together, an estimate of its share of the
compressed download (compression across crates is not additive).
"""
import csv, gzip, io, re, subprocess, sys
from collections import defaultdict

wasm = sys.argv[1] if len(sys.argv) > 1 else "dist/tiltlab_bg.wasm"
out = subprocess.run(["twiggy", "top", "-n", "10000000", "--format", "csv", wasm],
                     check=True, capture_output=True, text=True).stdout
STD = {"core", "alloc", "std", "compiler_builtins", "__rustc", "dlmalloc", "panic_abort"}
# The first segment of each path (`alloc::vec::Vec` is alloc, not vec).
ident = re.compile(r"(?<![A-Za-z0-9_:])([A-Za-z_][A-Za-z0-9_]*)::")
sizes = defaultdict(int)
rows = 0
for row in csv.DictReader(io.StringIO(out)):
    name, size = row["Name"], int(row["ShallowSize"])
    rows += 1
    if name.startswith('"function names"') or name.startswith("function names") or "subsection" in name:
        continue
    if name.startswith("data segment") or name.startswith("data["):
        crate = "(data: fonts, tables, strings)"
    elif name.startswith(("code[", "elem[", "type[", "global[", "table[", "import ", "export ", "wasm magic", "custom section")):
        crate = "(wasm structure)"
    else:
        crates = [m for m in ident.findall(name) if m not in STD]
        crate = crates[0] if crates else ("std" if ident.findall(name) else "(unnamed)")
        if crate in ("wasm_bindgen", "js_sys", "web_sys"):
            crate = "wasm_bindgen, js_sys, web_sys"
    sizes[crate] += size
total = sum(sizes.values())
print(f"| crate | raw bytes | share |")
print(f"|---|---:|---:|")
for crate, size in sorted(sizes.items(), key=lambda kv: -kv[1]):
    if size * 1000 < total * 5:
        continue
    print(f"| {crate} | {size:,} | {100 * size / total:.1f} % |")
rest = sum(s for s in sizes.values() if s * 1000 < total * 5)
print(f"| (crates under 0.5 % each) | {rest:,} | {100 * rest / total:.1f} % |")
print(f"| total (without the name section) | {total:,} | 100 % |")

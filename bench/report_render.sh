#!/bin/sh
# Prints the rendering benchmarks as a Markdown section.
# Usage: bench/report_render.sh <build dir>   (builds nothing; run after building render_bench)
set -eu
build="${1:?usage: bench/report_render.sh <build dir>}"
bin="$build/bench/render_bench"
if [ ! -x "$bin" ]; then
  echo "report_render.sh: $bin not found; build it with: cmake --build $build --target render_bench" >&2
  exit 2
fi
json="$(mktemp)"
trap 'rm -f "$json"' EXIT
OMP_WAIT_POLICY=PASSIVE "$bin" --benchmark_min_time=1 --benchmark_format=json >"$json" 2>/dev/null
python3 - "$json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
ctx = d["context"]
print("## Rendering (OSMesa llvmpipe, off-screen GL 4.5 core)\n")
print(f"Machine: {ctx.get('num_cpus')} CPUs at {ctx.get('mhz_per_cpu')} MHz; load average "
      f"{', '.join('%.2f' % x for x in ctx.get('load_avg', []))} while measuring.")
print("Field map: 1024x768 px, slice through a 100x50x30 cell-centred field, colour bar, "
      "isolines, 2 body sections, 4 electrodes, scale bar, axes, title; 4x MSAA.\n")
print("| benchmark | time per picture [ms] | pictures/s | note |")
print("|---|---:|---:|---|")
for b in d["benchmarks"]:
    name = b["name"].replace("/real_time", "")
    ms = b["real_time"] if b.get("time_unit") == "ms" else b["real_time"] / 1e6
    rate = 1000.0 / ms if ms > 0 else 0
    note = ""
    if "png_kB" in b:
        note = "PNG %.0f kB" % b["png_kB"]
    if name.startswith("BM_FieldMapRender"):
        note = "no PNG encoding"
    if name.startswith("BM_FieldMapEndToEnd"):
        note = (note + ", " if note else "") + "slice + render + PNG"
    print(f"| {name} | {ms:.1f} | {rate:.1f} | {note} |")
print("\nGoal: >= 20 field maps/s end to end (BM_FieldMapEndToEnd).")
PY

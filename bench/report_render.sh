#!/bin/sh
# Prints the rendering benchmarks as a Markdown section.
# Usage: bench/report_render.sh <build dir>   (run after building the render_bench target)
# Runs render_bench twice: with llvmpipe's default threads (wall-clock rate) and with
# LP_NUM_THREADS=0 (all rasterisation on the calling thread, so its CPU time is the whole
# cost of a picture: a load-independent figure for one dedicated core).
set -eu
build="${1:?usage: bench/report_render.sh <build dir>}"
bin="$build/bench/render_bench"
if [ ! -x "$bin" ]; then
  echo "report_render.sh: $bin not found; build it: cmake --build $build --target render_bench" >&2
  exit 2
fi
wall="$(mktemp)"
single="$(mktemp)"
trap 'rm -f "$wall" "$single"' EXIT
OMP_WAIT_POLICY=PASSIVE "$bin" --benchmark_min_time=1 --benchmark_format=json >"$wall" 2>/dev/null
OMP_WAIT_POLICY=PASSIVE LP_NUM_THREADS=0 "$bin" --benchmark_min_time=1 --benchmark_format=json \
  >"$single" 2>/dev/null
python3 - "$wall" "$single" <<'PY'
import json, sys
wall = json.load(open(sys.argv[1]))
single = {b["name"]: b for b in json.load(open(sys.argv[2]))["benchmarks"]}
ctx = wall["context"]
def ms(b, key):
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b.get("time_unit", "ns")]
    return b[key] * scale
print("## Rendering (OSMesa llvmpipe, off-screen OpenGL 4.5 core)\n")
print(f"Machine: {ctx.get('num_cpus')} CPUs at {ctx.get('mhz_per_cpu')} MHz; load average "
      f"{', '.join('%.2f' % x for x in ctx.get('load_avg', []))} when measured.\n")
print("Field map: 1024x768 px slice through a 100x50x30 cell-centred field, 4x MSAA, colour bar, "
      "isolines, body sections, 4 electrodes, scale bar, axes, title. `wall` uses llvmpipe's "
      "default threads; `1 core` is the CPU time with LP_NUM_THREADS=0 (the whole cost on one "
      "dedicated core).\n")
print("| benchmark | wall [ms] | wall pictures/s | 1 core [ms] | 1 core pictures/s | note |")
print("|---|---:|---:|---:|---:|---|")
for b in wall["benchmarks"]:
    name = b["name"]
    w = ms(b, "real_time")
    s = single.get(name)
    c = ms(s, "cpu_time") if s else float("nan")
    note = ""
    if name.startswith("BM_FieldMapRender"):
        note = "slice + render, no PNG"
    if name.startswith("BM_FieldMapEndToEnd"):
        note = "slice + render + PNG (%.0f kB)" % b.get("png_kB", 0)
    if name.startswith("BM_PngEncode"):
        note = "PNG encoding only"
    print(f"| {name.replace('/real_time', '')} | {w:.1f} | {1000 / w:.1f} | {c:.1f} | "
          f"{1000 / c if c > 0 else float('nan'):.1f} | {note} |")
print("\nGoal: >= 20 field maps/s end to end (BM_FieldMapEndToEnd).")
PY

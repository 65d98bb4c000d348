#!/usr/bin/env bash
# Oscillator section of docs/performance.md: runs bench/oscillators_bench (Google Benchmark)
# and the numpy baselines (bench/baselines/*.py) side by side in one run, and prints Markdown
# tables with times, speed-ups (goal >= 50x) and a check that both give the same statistics.
# Builds nothing: pass the build directory that holds bench/oscillators_bench.
#
#   bench/report_oscillators.sh build-paper > /tmp/osc.md
set -euo pipefail

if [[ $# -ne 1 ]]; then
  echo "usage: $0 <build dir>   (with bench/oscillators_bench built)" >&2
  exit 2
fi
BUILD=$1
HERE=$(cd "$(dirname "$0")" && pwd)
BENCH="$BUILD/bench/oscillators_bench"
if [[ ! -x "$BENCH" ]]; then
  echo "$0: $BENCH not found; build it first: cmake --build $BUILD --target oscillators_bench" >&2
  exit 2
fi
# A python3 with numpy (pyenv shims may lack it; Debian's /usr/bin/python3 has it).
PY=""
for p in python3 /usr/bin/python3; do
  if command -v "$p" >/dev/null 2>&1 && "$p" -c "import numpy" >/dev/null 2>&1; then PY=$p; break; fi
done
if [[ -z "$PY" ]]; then echo "$0: no python3 with numpy found" >&2; exit 2; fi

export OMP_WAIT_POLICY=PASSIVE
THREADS=${OMP_NUM_THREADS:-2}
export OMP_NUM_THREADS=$THREADS
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

"$BENCH" --benchmark_format=json --benchmark_out="$TMP/shoal.json" --benchmark_out_format=json \
  --benchmark_min_time=0.2 >/dev/null 2>"$TMP/bench.err"
"$PY" "$HERE/baselines/bifurcation_diagram.py" >"$TMP/np_diagram.json"
"$PY" "$HERE/baselines/coll_sweep.py" >"$TMP/np_coll.json"

"$PY" - "$TMP" "$THREADS" "$("$PY" -c 'import numpy; print(numpy.__version__)')" <<'EOF'
import json, sys, os
tmp, threads, npver = sys.argv[1], sys.argv[2], sys.argv[3]
shoal = {b["name"]: b for b in json.load(open(os.path.join(tmp, "shoal.json")))["benchmarks"]}
ctx = json.load(open(os.path.join(tmp, "shoal.json")))["context"]
npd = json.load(open(os.path.join(tmp, "np_diagram.json")))
npc = json.load(open(os.path.join(tmp, "np_coll.json")))
GOAL = 50.0

def sec(b, key):  # Google Benchmark time in seconds
    unit = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b.get("time_unit", "ns")]
    return b[key] * unit

print("## Oscillators (shoal vs numpy)\n")
print(f"Measured by `bench/report_oscillators.sh` on {ctx.get('num_cpus')} cores at "
      f"{ctx.get('mhz_per_cpu')} MHz (load average {', '.join(f'{x:.1f}' for x in ctx.get('load_avg', []))}); "
      f"shoal with OMP_NUM_THREADS={threads}, numpy {npver} single-threaded. Wall time is what a "
      "user waits; CPU time (all threads of the process) is less sensitive to other jobs on a "
      "shared machine.\n")

print("| workload | shoal wall | shoal CPU | numpy wall | numpy CPU | speed-up (wall) | speed-up (CPU) | goal >= 50x |")
print("|---|---|---|---|---|---|---|---|")
rows = [("bifurcation diagram 2000 alpha x 2000 steps", "BM_BifurcationDiagram2000x2000/process_time/real_time", npd),
        ("fig:Coll sweep m=2..30 x 100 attempts x 1e4 steps", "BM_CollSweep/process_time/real_time", npc)]
for label, name, np_res in rows:
    b = shoal[name]
    sw, sc = sec(b, "real_time"), sec(b, "cpu_time")
    nw, nc = np_res["seconds"], np_res["cpu_seconds"]
    su_w, su_c = nw / sw, nc / sc
    print(f"| {label} | {sw*1e3:.1f} ms | {sc*1e3:.1f} ms | {nw*1e3:.1f} ms | {nc*1e3:.1f} ms | "
          f"{su_w:.1f}x | {su_c:.1f}x | {'met' if su_w >= GOAL else 'not met'} |")

print("\n| benchmark | time per iteration | throughput |\n|---|---|---|")
for name, b in shoal.items():
    if name.startswith("BM_BifurcationDiagram") or name.startswith("BM_CollSweep"):
        continue
    t = sec(b, "real_time")
    thr = b.get("items_per_second", 0.0)
    extra = f", {b['gains_per_s']/1e9:.2f} G gains/s" if "gains_per_s" in b else ""
    print(f"| {name} | {t*1e9:.0f} ns | {thr/1e6:.1f} M updates/s{extra} |")

print("\nAgreement (different random draws, same statistics):\n")
print("| statistic | shoal | numpy | difference | tolerance | agree |\n|---|---|---|---|---|---|")
ok_all = True
c = shoal["BM_CollSweep/process_time/real_time"]
# 5 sigma of the difference of two means over 100 random gain sets (|dR/dG| ~ 0.7,
# sigma_G = sqrt(m) 3e-3/sqrt(12)); m > 20 leaves the synchronised regime (not compared).
for m in [2, 5, 10, 15, 20]:
    s, n = c[f"ratio_m{m}"], npc["mean_ratio"][str(m)]
    tol = 5 * 0.7 * (m ** 0.5) * 3e-3 / 12 ** 0.5 / 10 * 2 ** 0.5 + 1e-4
    ok = n is not None and abs(s - n) <= tol
    ok_all &= ok
    print(f"| fig:Coll mean ratio, m = {m} | {s:.5f} | {n:.5f} | {abs(s-n):.1e} | {tol:.1e} | {'yes' if ok else 'NO'} |")
d = shoal["BM_BifurcationDiagram2000x2000/process_time/real_time"]
for b in range(10):
    s, n = d[f"mean_x_bin{b}"], npd["mean_x"][str(b)]
    tol = 5e-3  # chaotic bins: 2e5 correlated samples of an O(0.2) spread
    ok = n is not None and abs(s - n) <= tol
    ok_all &= ok
    lo, hi = 2.8 + 0.08 * b, 2.8 + 0.08 * (b + 1)
    print(f"| diagram mean x, alpha in [{lo:.2f}, {hi:.2f}) | {s:.5f} | {n:.5f} | {abs(s-n):.1e} | {tol:.0e} | {'yes' if ok else 'NO'} |")
print(f"\nStatistics agree: {'yes' if ok_all else 'NO'}.")
EOF

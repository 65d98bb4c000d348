#!/usr/bin/env bash
# Engine performance section of docs/performance.md. Usage: bench/report_engine.sh BUILD_DIR
# Runs engine_bench (Part 3 triangle, one device moving, 10 s simulated) and prints Markdown.
set -euo pipefail
build="${1:?usage: $0 BUILD_DIR}"
bin="$build/bench/engine_bench"
[[ -x "$bin" ]] || { echo "missing $bin (cmake --build $build --target engine_bench)" >&2; exit 2; }
json="$(mktemp)"
trap 'rm -f "$json"' EXIT
OMP_WAIT_POLICY=PASSIVE OPENBLAS_NUM_THREADS=1 "$bin" --benchmark_format=json >"$json" 2>/dev/null
python3 - "$json" <<'PY'
import json, sys
data = json.load(open(sys.argv[1]))
print("## Engine: coupled loop, paper Part 3 triangle, one device moving, 10 s simulated\n")
print(f"Machine: {data['context'].get('num_cpus', '?')} CPUs, "
      f"{data['context'].get('mhz_per_cpu', '?')} MHz. Devices step every 2 ms "
      "(3 x 5000 ticks); physics dt = 20 ms; D3's AUV circles (r = 3 cm, 20 s per turn, facing along the path). 'resolve' "
      "is field.resolve_distance: the motion (translation + rotation x bounding radius) that triggers "
      "a re-solve.\n")
print("| case | cells | speed (sim s / wall s) | goal | wall [s] | physics | raster | solve | oscillators | io | re-solves | solver |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
for b in data["benchmarks"]:
    name = b["name"].replace("BM_", "").split("/")[0]
    goal = 10 if "2D" in name else 1
    ok = "met" if b.get("speed", 0) >= goal else "missed"
    solver = b.get("label", "").split(":")[0]
    print(f"| {name} | {int(b['cells'])} | {b['speed']:.1f} | >= {goal} ({ok}) | {b['wall_s']:.2f} | "
          f"{b['physics_s']:.2f} | {b['raster_s']:.2f} | {b['solve_s']:.2f} | {b['osc_s']:.2f} | "
          f"{b['io_s']:.2f} | {int(b['resolves'])} | {solver} |")
print()
for b in data["benchmarks"]:
    print(f"- {b['name'].replace('BM_', '')}: {b.get('label', '')}")
PY

#!/usr/bin/env bash
# Field section of docs/performance.md: runs bench/field_bench (all grids, including the big
# ones) in one process, so every ratio compares numbers measured side by side, and prints
# Markdown tables with the goals marked met / not met.
#
#   bash bench/report_field.sh build-x          # build dir with field_bench built
#   FIELD_BENCH_FILTER='2d_256|3d_100' bash bench/report_field.sh build-x   # a subset
#   FIELD_BENCH_JSON=run.json bash bench/report_field.sh build-x   # tables from a saved run
#                                  # (field_bench --benchmark_out=run.json, SHOAL_BENCH_BIG=1)
#
# Tables give wall-clock times; the goals also give the CPU time of all threads (CHOLMOD runs
# OpenBLAS threads, PFMG and multigrid one), which is less sensitive to other load on a shared
# machine.
set -euo pipefail
build=${1:?usage: report_field.sh <build dir>}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bench="$build/bench/field_bench"
[ -x "$bench" ] || bench="$here/$build/bench/field_bench"
[ -x "$bench" ] || { echo "report_field.sh: $build/bench/field_bench not built" >&2; exit 1; }

export OMP_WAIT_POLICY=PASSIVE
json=$(mktemp)
strategy=$(mktemp)
trap 'rm -f "$json" "$strategy"' EXIT
"$bench" --strategy > "$strategy"
if [ -n "${FIELD_BENCH_JSON:-}" ]; then
  cp "$FIELD_BENCH_JSON" "$json"
else
  # SHOAL_BENCH_BIG=0 leaves out 1024^2, 64^3 and 128^3 (a quicker report).
  if [ "${SHOAL_BENCH_BIG:-1}" = "1" ]; then export SHOAL_BENCH_BIG=1; else unset SHOAL_BENCH_BIG; fi
  timeout 3600 "$bench" --benchmark_filter="${FIELD_BENCH_FILTER:-.}" \
    --benchmark_format=json --benchmark_out="$json" --benchmark_out_format=json >/dev/null
fi

python3 - "$json" "$strategy" <<'PY'
import json, sys
runs = json.load(open(sys.argv[1]))["benchmarks"]
strategy = open(sys.argv[2]).read().strip()

def key(name):  # strip the "/min_time:0.300" (or "/iterations:N")/process_time/real_time" suffixes
    return "/".join(p for p in name.split("/")
                    if not p.startswith(("min_time", "iterations:"))
                    and p not in ("process_time", "real_time"))

res = {key(b["name"]): b for b in runs if b.get("run_type", "iteration") == "iteration"}
unit = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}
def ms(name):
    b = res.get(name)
    return None if b is None else b["real_time"] * unit[b["time_unit"]]
def cpu(name):  # CPU time of all threads of the process
    b = res.get(name)
    return None if b is None else b["cpu_time"] * unit[b["time_unit"]]
def ctr(name, c):
    b = res.get(name)
    return None if b is None else b.get(c)
def f(v, digits=3):
    if v is None: return "-"
    return f"{v:.{digits}g}"
def t(v):
    if v is None: return "-"
    return f"{v/1e3:.2f} s" if v >= 1000 else f"{v:.3g} ms"
def mb(v):
    return "-" if v is None else f"{v/1e6:.0f} MB" if v >= 1e6 else f"{v/1e3:.0f} kB"

grids = []
for n in res:
    g = n.split("/")[1]
    if g not in grids: grids.append(g)

print("## Field solvers")
print()
print("Synthetic problems (`bench/field_synthetic.h`): uniform water (0.05 S/m, 1 cm cells) with")
print("one insulating 12 x 8 x 8-cell obstacle (12 x 8 in 2D); the field update moves it by one")
print("cell and re-solves 4 emitters. Wall-clock times of `bench/field_bench` (Google Benchmark),")
print("one run of `bash bench/report_field.sh <build>`. PFMG-PCG and multigrid-PCG at their default")
print("tolerances (PFMG 1e-10 in 3D, 1e-11 in 2D; multigrid 1e-10; docs/solver-tolerance.md: R")
print("within 1e-6 relative of CHOLMOD on every pair), so the iterative solvers and CHOLMOD are")
print("compared at the same accuracy in R; the R err columns check it on the benchmarked states.")
print("Load average at the end of the run:")
print(f"{open('/proc/loadavg').read().split()[0]} on {__import__('os').cpu_count()} cores (a shared machine).")
print()
print("### Automatic solver choice (`field/solver_strategy.h`)")
print()
print(strategy)
print()
print("### Assembly (rasterising a box obstacle, smooth sub-cell faces)")
print()
print("| grid | cells | time |")
print("|---|---|---|")
for g in grids:
    if ms(f"assembly/{g}") is not None:
        print(f"| {g} | {f(ctr(f'assembly/{g}', 'cells'), 7)} | {t(ms(f'assembly/{g}'))} |")
print()
print("### CHOLMOD")
print()
print("Setup = symbolic analysis + numeric factorisation (supernodal); analysis = setup - refactor")
print("(derived); updown = rank-k up/downdate of the simplicial LDL' factor for the one-cell move;")
print("factor memory = CHOLMOD's symbolic size, est. = solver_strategy's model, heap held = bytes")
print("malloc reports held by the set-up solver (factor, matrix, workspace).")
print()
print("| grid | setup | refactor | analysis | updown | solve 1 RHS | solve 4 | solve 8 | nnz(L) | nnz(L) est. | factor memory | est. | heap held |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for g in grids:
    s, r = ms(f"cholmod_setup/{g}"), ms(f"cholmod_refactor/{g}")
    if s is None: continue
    a = None if r is None else max(s - r, 0)
    print(f"| {g} | {t(s)} | {t(r)} | {t(a)} | {t(ms(f'cholmod_updown/{g}'))} | "
          f"{t(ms(f'cholmod_solve/{g}/rhs1'))} | {t(ms(f'cholmod_solve/{g}/rhs4'))} | "
          f"{t(ms(f'cholmod_solve/{g}/rhs8'))} | {f(ctr(f'cholmod_setup/{g}', 'nnz_L'))} | "
          f"{f(ctr(f'cholmod_setup/{g}', 'nnz_L_est'))} | {mb(ctr(f'cholmod_setup/{g}', 'factor_bytes'))} | "
          f"{mb(ctr(f'cholmod_setup/{g}', 'factor_bytes_est'))} | {mb(ctr(f'cholmod_setup/{g}', 'heap_bytes'))} |")
print()
print("### PFMG-PCG (hypre Struct, 1 rank)")
print()
print("| grid | setup | iterations / RHS | solve 1 RHS | solve 4 | solve 8 | memory est. | heap held |")
print("|---|---|---|---|---|---|---|---|")
for g in grids:
    s = ms(f"pfmg_setup/{g}")
    if s is None: continue
    print(f"| {g} | {t(s)} | {f(ctr(f'pfmg_solve/{g}/rhs4', 'iterations_per_rhs'))} | "
          f"{t(ms(f'pfmg_solve/{g}/rhs1'))} | {t(ms(f'pfmg_solve/{g}/rhs4'))} | "
          f"{t(ms(f'pfmg_solve/{g}/rhs8'))} | {mb(ctr(f'pfmg_setup/{g}', 'bytes_est'))} | "
          f"{mb(ctr(f'pfmg_setup/{g}', 'heap_bytes'))} |")
print()
print("### Multigrid-PCG (shoal's own, `field/multigrid_solver.h`, 1 thread)")
print()
print("| grid | setup | iterations / RHS | solve 1 RHS | solve 4 | solve 8 | memory est. | heap held |")
print("|---|---|---|---|---|---|---|---|")
for g in grids:
    s = ms(f"multigrid_setup/{g}")
    if s is None: continue
    print(f"| {g} | {t(s)} | {f(ctr(f'multigrid_solve/{g}/rhs4', 'iterations_per_rhs'))} | "
          f"{t(ms(f'multigrid_solve/{g}/rhs1'))} | {t(ms(f'multigrid_solve/{g}/rhs4'))} | "
          f"{t(ms(f'multigrid_solve/{g}/rhs8'))} | {mb(ctr(f'multigrid_setup/{g}', 'bytes_est'))} | "
          f"{mb(ctr(f'multigrid_setup/{g}', 'heap_bytes'))} |")
print()
print("### Field update: obstacle moves one cell, 4 emitters re-solved")
print()
print("\"+ solve\": the 4 full potentials (what field maps need; R read from them). \"+ readings\":")
print("only R, as FieldSolver::SolveTransfer gets it (LinearSolver::SolveBilinear: sparse forward")
print("solves y = L^-1 P w with the factor, R = y_r' D^-1 y_e; readings = the 4 emitter pairs + 4")
print("receiver pairs). Up/downdate paths run two whole cycles of max_consecutive_updowns")
print("up/downdates + one refactorisation, so the periodic refactorisation and SolveBilinear's")
print("accuracy checks (a full solve every bilinear_check_interval up/downdates) are included at")
print("their real rate. R diff = max |R_readings - R_full solve| / max |R| on the last state.")
print("R err PFMG / multigrid (warm paths) = max over the 8 x 4 R entries of the last state of")
print("|R - R_CHOLMOD| / |R_CHOLMOD|, R_CHOLMOD from a CHOLMOD solve of that state.")
print()
print("| grid | changed cells | CHOLMOD refactor + solve | CHOLMOD refactor + readings | CHOLMOD updown + solve | CHOLMOD updown + readings | R diff (readings) | PFMG warm | PFMG cold | PFMG warm iterations / RHS | multigrid warm | multigrid cold | multigrid warm iterations / RHS | R err PFMG vs CHOLMOD | R err multigrid vs CHOLMOD | refactor + solve / best incremental |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
incremental = {"CHOLMOD updown + solve": "cholmod_updown",
               "CHOLMOD updown + readings": "cholmod_updown_readings",
               "PFMG warm": "pfmg_warm",
               "multigrid warm": "multigrid_warm"}  # every incremental path that yields R
def fastest_path(g, names):  # (name, wall ms) of the fastest measured path among `names`
    paths = {k: ms(f"update/{g}/{incremental[k]}") for k in names}
    paths = {k: v for k, v in paths.items() if v is not None}
    return min(paths.items(), key=lambda kv: kv[1]) if paths else None
for g in grids:
    ref = ms(f"update/{g}/cholmod_refactor")
    fp = fastest_path(g, incremental)
    if fp is None: continue
    name, fastest = fp
    ratio = "-" if ref is None else f"{ref / fastest:.1f}x ({name})"
    changed = ctr(f"update/{g}/pfmg_warm", "changed_cells")
    if changed is None: changed = ctr(f"update/{g}/multigrid_warm", "changed_cells")
    diffs = [ctr(f"update/{g}/{p}", "R_max_rel_diff")
             for p in ("cholmod_updown_readings", "cholmod_refactor_readings")]
    diffs = [d for d in diffs if d is not None]
    print(f"| {g} | {f(changed, 6)} | {t(ref)} | {t(ms(f'update/{g}/cholmod_refactor_readings'))} | "
          f"{t(ms(f'update/{g}/cholmod_updown'))} | {t(ms(f'update/{g}/cholmod_updown_readings'))} | "
          f"{f(max(diffs), 2) if diffs else '-'} | "
          f"{t(ms(f'update/{g}/pfmg_warm'))} | {t(ms(f'update/{g}/pfmg_cold'))} | "
          f"{f(ctr(f'update/{g}/pfmg_warm', 'iterations_per_rhs'))} | "
          f"{t(ms(f'update/{g}/multigrid_warm'))} | {t(ms(f'update/{g}/multigrid_cold'))} | "
          f"{f(ctr(f'update/{g}/multigrid_warm', 'iterations_per_rhs'))} | "
          f"{f(ctr(f'update/{g}/pfmg_warm', 'R_rel_err_vs_cholmod'), 2)} | "
          f"{f(ctr(f'update/{g}/multigrid_warm', 'R_rel_err_vs_cholmod'), 2)} | {ratio} |")
print()
print("### Goals")
print()
print("Verdict: met only if both the wall-clock and the all-threads CPU ratio reach the goal.")
print()
print("| goal | measured (same run) | verdict |")
print("|---|---|---|")
def goal(label, g, need, names=tuple(incremental)):
    """Prints the goal row for grid g: CHOLMOD refactor + solve against the fastest (wall-clock)
    of the incremental paths `names`; returns that path's name, or None if not measured."""
    ref = ms(f"update/{g}/cholmod_refactor")
    fp = fastest_path(g, names)
    if ref is None or fp is None:
        print(f"| {label} | not measured in this run | - |")
        return None
    name, fastest = fp
    ratio = ref / fastest
    ref_cpu, fast_cpu = cpu(f"update/{g}/cholmod_refactor"), cpu(f"update/{g}/{incremental[name]}")
    cpu_ratio = ref_cpu / fast_cpu
    # Both clocks must agree: on a loaded shared machine the wall ratio alone can be far off.
    verdict = "met" if min(ratio, cpu_ratio) >= need else "**not met**"
    print(f"| {label} | wall: {t(ref)} refactor + solve vs {t(fastest)} {name} = {ratio:.1f}x; "
          f"CPU (all threads): {t(ref_cpu)} vs {t(fast_cpu)} = {cpu_ratio:.1f}x | {verdict} |")
    return name
goal("2D 256^2: incremental update (yielding R) >= 10x faster than refactorisation + solve", "2d_256x256", 10)
tank = "3d_100x50x30"
chosen = goal("3D 100x50x30 tank: incremental update (yielding R to 1e-6) >= 50x faster than CHOLMOD "
              "refactorisation + solve", tank, 50, ("multigrid warm", "PFMG warm"))
if chosen is not None:
    err = ctr(f"update/{tank}/{incremental[chosen]}", "R_rel_err_vs_cholmod")
    print()
    if err is None:
        print(f"R error of {chosen} against CHOLMOD on {tank}: not measured in this run.")
    else:
        within = "within" if err <= 1e-6 else "**not within**"
        print(f"Max R error of {chosen} against CHOLMOD on {tank} (8 x 4 entries of the last state, "
              f"|R - R_CHOLMOD| / |R_CHOLMOD|): {err:.2g}, {within} 1e-6.")
PY

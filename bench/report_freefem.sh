#!/usr/bin/env bash
# "Against a user's alternative" section of docs/performance.md: the static insulating tank
# (0.6 x 0.3 x 0.3 m, 0.05 S/m, collinear emitter and receiver dipoles, 7.5 cm long, centres
# 15 cm apart) solved to 1e-3 relative accuracy in the transfer resistance R by shoal
# (bench/field_static_tank) and by FreeFEM (bench/baselines/tank_static.edp, P2 elements,
# Dirac point sources). Method: docs/freefem-baseline.md.
#
#   bash bench/report_freefem.sh build-x        # build dir with bench/field_static_tank built
#   SHOAL_M='10 20' FREEFEM_M='2 5' bash bench/report_freefem.sh build-x   # other resolutions
#
# Resolutions are h = 7.5 cm / m (every electrode on a cell corner / mesh vertex). Each tool is
# refined through its list and stops at the first run within 1e-3 of the exact R, or after a
# run that took longer than 60 s wall; the first grid that meets it is run again with the
# iterative tolerance 1e-6 instead of 1e-10 (both tools). SHOAL_CHOLMOD_M (default 10) sets
# the one CHOLMOD row. Runtime about 3 min on the loaded 2-core machine (load average ~13).
# The unquoted $(...) in `set --` split result fields into words on purpose:
# shellcheck disable=SC2046
set -euo pipefail
build=${1:?usage: report_freefem.sh <build dir>}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bench="$build/bench/field_static_tank"
[ -x "$bench" ] || bench="$here/$build/bench/field_static_tank"
[ -x "$bench" ] || { echo "report_freefem.sh: $build/bench/field_static_tank not built" >&2; exit 1; }
edp="$here/bench/baselines/tank_static.edp"
ff=$(command -v FreeFem++-nw || true)

export OMP_WAIT_POLICY=PASSIVE
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
rows="$tmp/rows"  # tool|method|m|h|unknowns|R|wall|cpu|detail|solver tolerance
: > "$rows"
tol=1e-3
limit=60
exact=$("$bench" --exact | awk '$1 == "EXACT" {print $2}')
hof() { awk -v m="$1" 'BEGIN {printf "%.15g", 0.075 / m}'; }
passes() { awk -v r="$1" -v e="$exact" -v t="$tol" 'BEGIN {d = r / e - 1; exit !(d <= t && -d <= t)}'; }
slow() { awk -v w="$1" -v l="$limit" 'BEGIN {exit !(w > l)}'; }

# ---- shoal: multigrid-PCG (the fast one-shot solver), then CHOLMOD (what the automatic strategy
# picks for a static geometry while the factor fits its 1 GB budget) at one resolution.
# Then the passing grid once more at the looser iterative tolerance 1e-6 (both tools).
auto_reason=""
shoal_run() {  # shoal_run <solver> <m> <tol> <label>: appends a row, sets r and wall
  out=$("$bench" --solver "$1" --tol "$3" "$(hof "$2")")
  set -- "$@" $(echo "$out" | awk '$1 == "RESULT" {print $5, $7, $9, $13, $15}')
  [ -n "${9:-}" ] || { echo "report_freefem.sh: field_static_tank gave no RESULT (m = $2)" >&2; exit 1; }
  echo "shoal|$4|$2|$5|$6 cells|$7|$8|$9||$3" >> "$rows"
  r=$7 wall=$8
  auto_reason=$(echo "$out" | sed -n 's/^AUTO //p')
}
shoal_pass=""
for m in ${SHOAL_M:-10 20 25 29 30}; do
  shoal_run multigrid "$m" 1e-10 "multigrid-PCG, tol 1e-10"
  if passes "$r"; then shoal_pass=$m; break; fi
  if slow "$wall"; then break; fi
done
reason_finest=$auto_reason
[ -z "$shoal_pass" ] || shoal_run multigrid "$shoal_pass" 1e-6 "multigrid-PCG, tol 1e-6"
shoal_run cholmod "${SHOAL_CHOLMOD_M:-10}" 1e-10 "CHOLMOD"

# ---- FreeFEM: process wall/CPU time minus the start-up of the same script (-startup mode,
# best of 3); mesh writing (in place of cube(), see the .edp) and the solve are both counted.
ff_version="not installed"
if [ -n "$ff" ]; then
  ff_version="Debian freefem++ $(dpkg-query -W -f='${Version}' freefem++ 2>/dev/null || echo '?')"
  TIMEFORMAT='%R %U %S'
  timed() {  # timed <out prefix> cmd... : prints "wall cpu" of the command
    local out=$1
    shift
    { time "$@" > "$out.out" 2>&1; } 2> "$tmp/t" || { cat "$out.out" >&2; return 1; }
    awk '{print $1, $2 + $3}' "$tmp/t"
  }
  start_wall=1e9 start_cpu=1e9
  for _ in 1 2 3; do
    set -- $(timed "$tmp/s" "$ff" -v 0 "$edp" -startup)
    start_wall=$(awk -v a="$start_wall" -v b="$1" 'BEGIN {print (b < a ? b : a)}')
    start_cpu=$(awk -v a="$start_cpu" -v b="$2" 'BEGIN {print (b < a ? b : a)}')
  done
  freefem_run() {  # freefem_run <m> <CG tolerance>: appends a row, sets r and wall
    local h
    h=$(hof "$1")
    set -- "$@" $(timed "$tmp/w" "$ff" -v 0 "$edp" -h "$h" -writemesh "$tmp/tank.mesh")
    set -- "$@" $(timed "$tmp/r" "$ff" -v 0 "$edp" -h "$h" -mesh "$tmp/tank.mesh" -solver cg -cgtol "$2")
    rm -f "$tmp/tank.mesh"
    # $3 $4: mesh-writing run wall, CPU; $5 $6: solving run wall, CPU.
    local ndof detail cpu
    set -- "$@" $(awk '$1 == "RESULT" {print $7, $9, $11, $13, $15}' "$tmp/r.out")
    [ -n "${11:-}" ] || { echo "report_freefem.sh: tank_static.edp gave no RESULT (m = $1)" >&2; exit 1; }
    ndof=$7 r=$8
    detail="mesh write $3 s wall; solving run $5 s wall, in-script CPU: read ${9} s, assembly ${10} s, CG ${11} s"
    wall=$(awk -v a="$3" -v b="$5" -v s="$start_wall" 'BEGIN {printf "%.3f", a + b - 2 * s}')
    cpu=$(awk -v a="$4" -v b="$6" -v s="$start_cpu" 'BEGIN {printf "%.3f", a + b - 2 * s}')
    echo "FreeFEM|P2, CG + diagonal, tol $2|$1|$h|$ndof dofs|$r|$wall|$cpu|$detail|$2" >> "$rows"
  }
  freefem_pass=""
  for m in ${FREEFEM_M:-2 5 6 8}; do
    freefem_run "$m" 1e-10
    if passes "$r"; then freefem_pass=$m; break; fi
    if slow "$wall"; then break; fi
  done
  [ -z "$freefem_pass" ] || freefem_run "$freefem_pass" 1e-6
fi

python3 - "$rows" "$exact" "$tol" "$ff_version" "$reason_finest" "${start_wall:-}" <<'PY'
import os, sys
rows = [l.rstrip("\n").split("|") for l in open(sys.argv[1]) if l.strip()]
exact, tol, ff_version, auto_reason, start = (float(sys.argv[2]), float(sys.argv[3]), sys.argv[4],
                                              sys.argv[5], sys.argv[6])
print("## Against a user's alternative: FreeFEM on the static tank")
print()
print("The insulating tank 0.6 x 0.3 x 0.3 m of water (0.05 S/m); emitter E- (0.15, 0.15, 0.15) m,")
print("E+ (0.225, 0.15, 0.15) m; receiver R- (0.30, 0.15, 0.15) m, R+ (0.375, 0.15, 0.15) m (collinear")
print("dipoles 7.5 cm long, centres 15 cm apart). Exact transfer resistance from the Neumann Green's")
print(f"function of the box: R = {exact:.9g} ohm. Each tool refines h = 7.5 cm / m until")
print(f"|R/R_exact - 1| <= {tol:g}, iterative tolerance 1e-10; the first grid that meets it is run")
print("again at tolerance 1e-6. shoal: plain solve (field/ has no homogeneous-tank calibration),")
print("timed inside the process from grid construction to R. FreeFEM")
print(f"({ff_version}): process times minus the script's start-up ({start} s wall);")
print("mesh generation + mesh read + P2 assembly + Dirac loads + CG solve + point evaluation.")
print("Method: docs/freefem-baseline.md. Wall and CPU (all threads) seconds; load average at the")
print(f"end of the run: {open('/proc/loadavg').read().split()[0]} on {os.cpu_count()} cores (shared machine:")
print("compare the CPU column).")
print()
print("| tool | method | h | unknowns | R [ohm] | rel. error | wall | CPU | meets 1e-3 |")
print("|---|---|---|---|---|---|---|---|---|")
best = {}
for tool, method, m, h, unk, r, wall, cpu, detail, stol in rows:
    r, wall, cpu = float(r), float(wall), float(cpu)
    err = r / exact - 1
    ok = abs(err) <= tol
    if ok and ((tool, stol) not in best or wall < best[(tool, stol)][0]):
        best[(tool, stol)] = (wall, cpu, float(h), unk, method)
    print(f"| {tool} | {method} | {float(h)*1e3:.3g} mm | {unk} | {r:.6f} | {err:+.2e} | "
          f"{wall:.2f} s | {cpu:.2f} s | {'yes' if ok else 'no'} |")
print()
for tool, method, m, h, unk, r, wall, cpu, detail, stol in rows:
    if detail:
        print(f"- FreeFEM h = {float(h)*1e3:.3g} mm, tol {stol}: {detail}.")
print(f"- shoal's automatic strategy (static geometry, 1 RHS) at the finest multigrid grid: {auto_reason}.")
print()
for stol in ("1e-10", "1e-6"):
    s, f = best.get(("shoal", stol)), best.get(("FreeFEM", stol))
    if s and f:
        print(f"- **At 1e-3 accuracy, tolerance {stol}: FreeFEM / shoal = {f[0]/s[0]:.2f}x wall, "
              f"{f[1]/s[1]:.2f}x CPU** (> 1: shoal faster). shoal {s[0]:.2f} s wall / {s[1]:.2f} s CPU "
              f"(h = {s[2]*1e3:.3g} mm, {s[3]}); FreeFEM {f[0]:.2f} s / {f[1]:.2f} s "
              f"(h = {f[2]*1e3:.3g} mm, {f[3]}).")
for tool in ("shoal", "FreeFEM"):
    if (tool, "1e-10") in best:
        continue
    tr = [x for x in rows if x[0] == tool]
    if not tr:
        print(f"- {tool}: not run.")
        continue
    b = min(tr, key=lambda x: abs(float(x[5]) / exact - 1))
    print(f"- {tool} did not reach 1e-3 on the resolutions run (list exhausted or a run over 60 s); best: "
          f"{float(b[5]) / exact - 1:+.2e} at h = {float(b[3])*1e3:.3g} mm ({float(b[6]):.2f} s wall).")
PY

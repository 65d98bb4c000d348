#!/usr/bin/env bash
# Acceptance check of `shoal batch` on a 200-run sweep of a paper scene
# (scenes/sweeps/part3_triangle_k2_sweep.toml: 20 values of D2's k2 x 10 seeds).
# Runs the sweep four ways and requires byte-identical results.csv:
#   A  locally, --jobs 2
#   B  locally, --jobs 2, SIGKILL of the batch's process group after ~1/3 of the runs,
#      then the same command again to completion (resume)
#   C  under mpirun with 2 ranks (--jobs 1 each)
#   D  as 2 shards (--shard 0/2, then 1/2), merged with --merge
# and that each of A-D wrote sweep_plot.png. Prints timings and PASS/FAIL; exit 1 on failure.
#
# Usage: bash tools/check_batch_200.sh [SHOAL_BINARY] [OUT_DIR]
#   defaults: build-batch/tools/shoal, /tmp/check_batch_200 (removed and recreated)
set -u

cd "$(dirname "$0")/.."
SHOAL=$(realpath "${1:-build-batch/tools/shoal}")
OUT=${2:-/tmp/check_batch_200}
SCENE=scenes/sweeps/part3_triangle_k2_sweep.toml
TOTAL=200
KILL_AFTER=67   # ~1/3 of the runs finished when B is killed
export OMP_WAIT_POLICY=PASSIVE

rm -rf "$OUT"
mkdir -p "$OUT"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'; }
# Runs that finished: each run's folder gets summary.json when its `shoal run` ends.
finished_runs() { find "$1/runs" -name summary.json 2>/dev/null | wc -l; }

# A: local, 2 jobs.
t0=$(now)
"$SHOAL" batch "$SCENE" -o "$OUT/A" --jobs 2 >"$OUT/A.log" 2>&1
rc=$?
tA=$(elapsed "$t0" "$(now)")
[ $rc -eq 0 ] || fail "A exited $rc (see $OUT/A.log)"
echo "A local --jobs 2:           ${tA} s (exit $rc)"

# B: local, killed with SIGKILL after ~1/3 of the runs, then resumed.
t0=$(now)
setsid "$SHOAL" batch "$SCENE" -o "$OUT/B" --jobs 2 >"$OUT/B.kill.log" 2>&1 &
pid=$!   # setsid: the batch leads its own process group, pgid == pid
while kill -0 "$pid" 2>/dev/null && [ "$(finished_runs "$OUT/B")" -lt $KILL_AFTER ]; do
  sleep 0.05
done
kill -KILL -- -"$pid" 2>/dev/null
wait "$pid" 2>/dev/null
at_kill=$(finished_runs "$OUT/B")
tB1=$(elapsed "$t0" "$(now)")
if [ "$at_kill" -ge $TOTAL ]; then
  fail "B finished all $TOTAL runs before the kill; the resume is not tested"
fi
t0=$(now)
"$SHOAL" batch "$SCENE" -o "$OUT/B" --jobs 2 >"$OUT/B.log" 2>&1
rc=$?
tB2=$(elapsed "$t0" "$(now)")
[ $rc -eq 0 ] || fail "B (resume) exited $rc (see $OUT/B.log)"
echo "B killed after ${at_kill}/${TOTAL} finished runs: ${tB1} s, resume: ${tB2} s (exit $rc)"

# C: mpirun, 2 ranks.
t0=$(now)
timeout 900 mpirun --allow-run-as-root --oversubscribe --mca btl self,vader -np 2 \
  "$SHOAL" batch "$SCENE" -o "$OUT/C" --jobs 1 >"$OUT/C.log" 2>&1
rc=$?
tC=$(elapsed "$t0" "$(now)")
[ $rc -eq 0 ] || fail "C (mpirun -np 2) exited $rc (see $OUT/C.log)"
echo "C mpirun -np 2, --jobs 1:   ${tC} s (exit $rc)"

# D: two shards one after another, then a merge.
t0=$(now)
for k in 0 1; do
  "$SHOAL" batch "$SCENE" -o "$OUT/D.shard$k" --jobs 2 --shard "$k/2" >"$OUT/D.shard$k.log" 2>&1
  rc=$?
  [ $rc -eq 0 ] || fail "D shard $k/2 exited $rc (see $OUT/D.shard$k.log)"
done
"$SHOAL" batch --merge "$OUT/D.shard0" "$OUT/D.shard1" -o "$OUT/D" >"$OUT/D.merge.log" 2>&1
rc=$?
tD=$(elapsed "$t0" "$(now)")
[ $rc -eq 0 ] || fail "D merge exited $rc (see $OUT/D.merge.log)"
echo "D 2 shards + merge:         ${tD} s (merge exit $rc)"

# Compare.
rows=$(($(wc -l <"$OUT/A/results.csv" 2>/dev/null || echo 1) - 1))
[ "$rows" -eq $TOTAL ] || fail "A/results.csv has $rows rows, expected $TOTAL"
complete=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "status") c = i; next }
                    $c == "complete" { n++ } END { print n + 0 }' "$OUT/A/results.csv" 2>/dev/null)
[ "$complete" = "$TOTAL" ] || fail "A/results.csv: $complete of $TOTAL runs complete"
for m in B C D; do
  if cmp "$OUT/A/results.csv" "$OUT/$m/results.csv"; then
    echo "cmp A/results.csv $m/results.csv: identical"
  else
    fail "$m/results.csv differs from A/results.csv"
  fi
done
for m in A B C D; do
  [ -s "$OUT/$m/sweep_plot.png" ] || fail "$m/sweep_plot.png missing"
done
echo "sweep plot: $OUT/A/sweep_plot.png ($(stat -c %s "$OUT/A/sweep_plot.png" 2>/dev/null || echo 0) bytes)"

if [ $failures -eq 0 ]; then
  echo "PASS"
  exit 0
fi
echo "FAIL ($failures problems)"
exit 1

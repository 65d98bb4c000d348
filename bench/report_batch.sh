#!/usr/bin/env bash
# Batch section of docs/performance.md: throughput of `shoal batch` (runs per second) on the
# small test sweep (tests/batch/data/small_sweep.toml, 6 runs) with 1 and 2 local jobs and
# with 2 MPI ranks of 1 job each, each from an empty result folder.
#
#   bash bench/report_batch.sh build-x      # build dir with the shoal program built
set -euo pipefail
build=${1:?usage: report_batch.sh <build dir>}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
shoal="$build/tools/shoal"
[ -x "$shoal" ] || shoal="$here/$build/tools/shoal"
[ -x "$shoal" ] || { echo "report_batch.sh: $build/tools/shoal not built" >&2; exit 1; }
sweep="$here/tests/batch/data/small_sweep.toml"
export OMP_WAIT_POLICY=PASSIVE OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Wall time in seconds of "$@" (fails the section when the batch fails).
seconds() {
  local t0 t1
  t0=$(date +%s.%N)
  "$@" 2> "$work/log" || { cat "$work/log" >&2; return 1; }
  t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc -l
}
runs=$(( $(grep -c . <("$shoal" batch "$sweep" -o "$work/dry" --dry-run 2>/dev/null)) ))
t1=$(seconds "$shoal" batch "$sweep" -o "$work/j1" --jobs 1)
t2=$(seconds "$shoal" batch "$sweep" -o "$work/j2" --jobs 2)
tm=$(seconds timeout 600 mpirun --allow-run-as-root --oversubscribe --mca btl self,vader -np 2 \
       "$shoal" batch "$sweep" -o "$work/mpi" --jobs 1)
same=yes
cmp -s "$work/j1/results.csv" "$work/j2/results.csv" && cmp -s "$work/j1/results.csv" "$work/mpi/results.csv" || same=no

rate() { echo "scale=3; $runs / $1" | bc -l; }
echo "## Batch runs"
echo
echo "\`shoal batch\` on tests/batch/data/small_sweep.toml ($runs runs of \`shoal run\`, each a child"
echo "process, OMP_NUM_THREADS=1), from an empty result folder; $(getconf _NPROCESSORS_ONLN) cores shared with other work (mpirun adds its start-up time)."
echo
echo "| schedule | wall time | runs/s | speed-up |"
echo "|---|---|---|---|"
printf "| 1 job | %.2f s | %s | 1.00 |\n" "$t1" "$(rate "$t1")"
printf "| 2 jobs | %.2f s | %s | %.2f |\n" "$t2" "$(rate "$t2")" "$(echo "$t1 / $t2" | bc -l)"
printf "| mpirun -np 2, 1 job each | %.2f s | %s | %.2f |\n" "$tm" "$(rate "$tm")" "$(echo "$t1 / $tm" | bc -l)"
echo
echo "results.csv byte-identical across the three schedules: **$same**."

#!/usr/bin/env bash
# End-to-end test of `shoal batch` with the real `shoal run` (ctest: batch_end_to_end, label
# "mpi"). Asserts that results.csv is byte-identical for --jobs 1, --jobs 2, three shards
# merged, and mpirun -np 2; that a second batch skips finished runs and a changed value reruns
# only its runs; that a batch killed with SIGKILL leaves no run behind and resumes to the same
# table; that SIGINT marks runs interrupted; and that a typo in a swept path fails with exit 2
# before any folder is written.
#
#   tests/batch/end_to_end.sh <shoal executable> <sweep file with 6 runs> <scratch dir>
set -euo pipefail
shoal=$1 sweep=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
rows() { echo $(( $(wc -l < "$1") - 1 )); }
same() { cmp "$1" "$2" || { diff "$1" "$2" | head -20 >&2; fail "$1 differs from $2"; }; }
# Processes (any) whose working directory is inside folder $1: runs left behind.
runs_alive() {
  local n=0 p
  for p in /proc/[0-9]*; do
    case "$(readlink "$p/cwd" 2>/dev/null)" in "$1"/*) n=$((n + 1)) ;; esac
  done
  echo $n
}
# Waits until some run in folder $1 has completed (its run.json says so).
wait_first_complete() {
  for _ in $(seq 1 600); do
    if grep -lqs '"status": "complete"' "$1"/runs/*/run.json 2>/dev/null; then return 0; fi
    sleep 0.1
  done
  fail "no run of $1 completed within 60 s"
}

echo "== one process, 2 jobs"
"$shoal" batch "$sweep" -o "$work/j2" --jobs 2 2> "$work/j2.log" || { cat "$work/j2.log"; fail "batch --jobs 2"; }
total=$(rows "$work/j2/results.csv")
[ "$total" -ge 2 ] || fail "results.csv has $total rows"
complete=$(grep -c ',complete,' "$work/j2/results.csv" || true)
[ "$complete" = "$total" ] || { cat "$work/j2/results.csv"; fail "$complete of $total runs complete"; }
head -1 "$work/j2/results.csv" | grep -q 'D1\.' || fail "no per-device metric columns: $(head -1 "$work/j2/results.csv")"

echo "== one process, 1 job"
"$shoal" batch "$sweep" -o "$work/j1" --jobs 1 2> "$work/j1.log" || fail "batch --jobs 1"
same "$work/j1/results.csv" "$work/j2/results.csv"

echo "== three shards one after another, merged"
for k in 2 0 1; do
  "$shoal" batch "$sweep" -o "$work/shard$k" --shard "$k/3" --jobs 2 2>> "$work/shards.log" || fail "shard $k/3"
done
SLURM_ARRAY_TASK_ID=1 "$shoal" batch "$sweep" -o "$work/shard1" --shard auto/3 2>> "$work/shards.log" \
  || fail "shard auto/3"
grep -q '0 runs to do' "$work/shards.log" || fail "shard auto/3 did not resume shard 1"
"$shoal" batch --merge "$work/shard0" "$work/shard1" "$work/shard2" -o "$work/merged" 2>> "$work/shards.log" \
  || fail "merge"
same "$work/merged/results.csv" "$work/j2/results.csv"

echo "== mpirun -np 2"
timeout 300 mpirun --allow-run-as-root --oversubscribe --mca btl self,vader -np 2 \
  "$shoal" batch "$sweep" -o "$work/mpi" --jobs 1 2> "$work/mpi.log" || { cat "$work/mpi.log"; fail "mpirun batch"; }
same "$work/mpi/results.csv" "$work/j2/results.csv"

echo "== resume: nothing to do, then a changed value reruns only its runs"
"$shoal" batch "$sweep" -o "$work/j2" 2> "$work/resume.log" || fail "resume"
grep -q "0 runs to do, $total already finished" "$work/resume.log" || { cat "$work/resume.log"; fail "resume reran runs"; }
same "$work/j2/results.csv" "$work/j1/results.csv"
changed="$work/changed.toml"
sed 's/values = \[-0.2, 0.0, 0.3\]/values = [-0.2, 0.0, 0.25]/' "$sweep" > "$changed"
cmp -s "$changed" "$sweep" && fail "could not change the sweep file"
"$shoal" batch "$changed" -o "$work/j2" 2> "$work/changed.log" || fail "changed sweep"
grep -q "2 runs to do, $((total - 2)) already finished" "$work/changed.log" || { cat "$work/changed.log"; fail "changed value: wrong reruns"; }
grep -q ',0.25,' "$work/j2/results.csv" || fail "changed value missing from results.csv"

echo "== SIGKILL mid-batch, then resume"
"$shoal" batch "$sweep" -o "$work/killed" --jobs 1 2> "$work/killed.log" &
pid=$!
wait_first_complete "$work/killed"
kill -KILL $pid
wait $pid 2>/dev/null || true
sleep 1
[ "$(runs_alive "$work/killed")" = 0 ] || fail "runs still alive after the batch was killed"
"$shoal" batch "$sweep" -o "$work/killed" --jobs 2 2> "$work/killed2.log" || fail "resume after SIGKILL"
grep -q "already finished" "$work/killed2.log" || fail "resume after SIGKILL skipped nothing"
same "$work/killed/results.csv" "$work/j1/results.csv"

echo "== SIGINT mid-batch"
"$shoal" batch "$sweep" -o "$work/sigint" --jobs 1 2> "$work/sigint.log" &
pid=$!
wait_first_complete "$work/sigint"
kill -INT $pid
code=0
wait $pid || code=$?
[ "$code" = 130 ] || { cat "$work/sigint.log"; fail "exit code after SIGINT is $code, expected 130"; }
[ "$(runs_alive "$work/sigint")" = 0 ] || fail "runs still alive after SIGINT"
grep -Eq '"status": "(interrupted|pending)"' "$work/sigint/manifest.json" || fail "no unfinished run marked"
"$shoal" batch "$sweep" -o "$work/sigint" --jobs 2 2> "$work/sigint2.log" || fail "resume after SIGINT"
same "$work/sigint/results.csv" "$work/j1/results.csv"

echo "== typo in a swept path"
sed 's/path = "device.D1.oscillator.k2"/path = "device.D1.oscilator.k2"/' "$sweep" > "$work/typo.toml"
code=0
"$shoal" batch "$work/typo.toml" -o "$work/typo" 2> "$work/typo.log" || code=$?
[ "$code" = 2 ] || fail "typo: exit code $code, expected 2"
grep -q "did you mean 'oscillator'" "$work/typo.log" || { cat "$work/typo.log"; fail "typo: no suggestion"; }
[ ! -e "$work/typo" ] || fail "typo: result folder was created"

echo "PASS: $total runs; results.csv identical for 1 job, 2 jobs, 3 shards, 2 MPI ranks, resumes"

#!/usr/bin/env bash
# Runs every paper scene (scenes/paper/*.toml, plus scenes/default.toml) into
# out/paper/<name>/ and prints one line per scene: name, exit code, wall time and the
# summary.json headline (devices' periods / amplitudes as the engine reports them).
# These runs back docs/paper-experiments.md.
#
# Usage: tools/run_paper_scenes.sh [SHOAL_BINARY] [OUT_ROOT] [NAME_PATTERN]
#   SHOAL_BINARY  default: build/tools/shoal (configure with -DCMAKE_BUILD_TYPE=Release)
#   OUT_ROOT      default: out/paper
#   NAME_PATTERN  shell glob on the scene name, default '*' (e.g. 'part3_*')
# Scenes run one at a time (each takes 4-60 s on a shared 2-core machine). Exit status 1 if
# any scene failed (its line then shows the last line of out/paper/<name>.log).
set -u
repo="$(cd "$(dirname "$0")/.." && pwd)"
shoal="$(realpath -m "${1:-$repo/build/tools/shoal}")"
out_root="$(realpath -m "${2:-$repo/out/paper}")"
cd "$repo"
pattern="${3:-*}"
export OMP_WAIT_POLICY=PASSIVE
if [[ ! -x "$shoal" ]]; then
  echo "run_paper_scenes.sh: no shoal binary at '$shoal' (build the 'shoal' target first)" >&2
  exit 2
fi
mkdir -p "$out_root"
failures=0
for scene in scenes/paper/*.toml scenes/default.toml; do
  name="$(basename "$scene" .toml)"
  # shellcheck disable=SC2053
  [[ $name == $pattern ]] || continue
  dir="$out_root/$name"
  start=$(date +%s%N)
  "$shoal" run "$scene" -o "$dir" >"$out_root/$name.log" 2>&1
  rc=$?
  ms=$((($(date +%s%N) - start) / 1000000))
  secs="$((ms / 1000)).$(printf '%03d' $((ms % 1000)) | cut -c1)"
  line=""
  if [[ -f "$dir/summary.json" ]] && command -v python3 >/dev/null; then
    line=$(python3 - "$dir/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
parts = []
devs = s.get("devices", [])
for d in devs[:4]:
    name = d.get("name", "?")
    if "impedance" in d:
        z = d["impedance"]
        item = f"{name}:Z={z.get('mean', 0):.2f}Ohm(min={z.get('min', 0):.2f},max={z.get('max', 0):.2f})"
        parts.append(item)
        continue
    rec = d.get("received", {})
    pp = rec.get("max", 0.0) - rec.get("min", 0.0)
    item = f"{name}:T={d.get('period')},recv_pp={pp:.3g}"
    if d.get("dac_clipped"):
        item += f",clipped={d['dac_clipped']}"
    k1 = d.get("k1", {})
    if k1.get("source") == "self-calibration":
        item += f",k1={k1.get('positive', 0):.3f}/{k1.get('negative', 0):.3f}"
    parts.append(item)
if len(devs) > 4:
    parts.append(f"(+{len(devs) - 4} devices)")
sync = s.get("sync", {})
parts.append(f"sync={sync.get('synchronised')}@{sync.get('sync_time')}")
print(s.get("status", "?"), " ".join(parts))
PY
)
  fi
  if [[ $rc -ne 0 ]]; then
    failures=$((failures + 1))
    line="FAILED: $(tail -n 1 "$out_root/$name.log")"
  fi
  printf '%-36s rc=%d %6ss %s\n' "$name" "$rc" "$secs" "$line"
done
echo "run_paper_scenes.sh: $failures scene(s) failed; outputs in $out_root/"
exit $((failures > 0 ? 1 : 0))

#!/usr/bin/env bash
# Builds the benchmarks, runs every section script (bench/report_<module>.sh), and writes
# docs/performance.md with the machine description and every table. Each section measures
# its comparisons side by side in one run and marks each goal met / not met.
#
#   bash bench/run_report.sh            # build dir ./build, writes docs/performance.md
#   bash bench/run_report.sh build-x    # another build dir
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-build}
cd "$here"
export OMP_WAIT_POLICY=PASSIVE
# Debian's python3 (with python3-numpy) ahead of any pyenv/venv python on PATH.
export PATH="/usr/bin:$PATH"

# Installs the report's extra packages (freefem++, ffmpeg) and builds everything in Release.
SHOAL_BENCH_DEPS=1 SHOAL_BUILD_DIR="$build" bash tools/setup.sh --tests

out=$(mktemp)
{
  echo "# shoal performance report"
  echo
  echo "Written by \`bash bench/run_report.sh\` on $(date -u +%Y-%m-%d) (shoal $(git describe --always --dirty 2>/dev/null || echo unknown))."
  echo "Every ratio below is measured side by side in one run of this script; machines are shared"
  echo "and noisy, so absolute times vary by tens of percent between runs, ratios much less."
  echo
  echo "## Machine"
  echo
  echo "| | |"
  echo "|---|---|"
  echo "| CPU | $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//') |"
  echo "| cores | $(nproc) |"
  echo "| memory | $(free -g | awk '/Mem:/{print $2}') GiB |"
  echo "| OS | $(. /etc/os-release; echo "$PRETTY_NAME") |"
  echo "| compiler | $(c++ --version | head -n1) |"
  echo "| BLAS | $(readlink -f /usr/lib/x86_64-linux-gnu/libblas.so.3) |"
  echo
  for section in field freefem oscillators engine render batch; do
    script="bench/report_${section}.sh"
    if [ -x "$script" ] || [ -f "$script" ]; then
      echo "running $script" >&2
      bash "$script" "$build" || echo "_section $section failed: see the script's output_"
      echo
    fi
  done
} > "$out"
mkdir -p docs
mv "$out" docs/performance.md
echo "wrote docs/performance.md"

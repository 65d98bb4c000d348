#!/usr/bin/env bash
# Installs the Debian packages shoal needs, then configures and builds shoal in ./build
# (Release). Non-interactive and idempotent: safe to run again.
#
#   bash tools/setup.sh            # what `shoal run` needs: packages, then the shoal program
#   bash tools/setup.sh --tests    # also the test packages; builds everything (tests, benchmarks,
#                                  # the Python module)
#   SHOAL_SKIP_BUILD=1 bash tools/setup.sh [--tests]   # install only
#   SHOAL_BENCH_DEPS=1 bash tools/setup.sh   # also freefem++ and ffmpeg (benchmark report)
#   SHOAL_BUILD_DIR=build-asan SHOAL_CMAKE_ARGS="-DSHOAL_SANITIZE=address,undefined" bash tools/setup.sh
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
tests=0
for arg in "$@"; do
  case "$arg" in
    --tests) tests=1 ;;
    *) echo "setup.sh: unknown option '$arg' (allowed: --tests)" >&2; exit 2 ;;
  esac
done
build_dir=${SHOAL_BUILD_DIR:-build}
export DEBIAN_FRONTEND=noninteractive

packages=(
  # toolchain
  build-essential g++ cmake ninja-build pkg-config git
  # numerics: Eigen, SuiteSparse (CHOLMOD + METIS), OpenBLAS (reference BLAS is ~27x slower)
  libeigen3-dev libsuitesparse-dev libopenblas0-openmp libopenblas-openmp-dev
  # multigrid for large 3D grids (brings OpenMPI)
  libhypre-dev openmpi-bin libopenmpi-dev
  # rigid bodies
  libbullet-dev
  # off-screen rendering, PNG, text
  libosmesa6-dev libpng-dev libfreetype-dev fonts-dejavu-core
  # scene files, command line, formatting
  libtomlplusplus-dev libcli11-dev libfmt-dev nlohmann-json3-dev
  # the Python module (pybind11 for Debian's python3 and its numpy)
  python3 python3-dev python3-numpy python3-pybind11 pybind11-dev
)

# Only for the tests and benchmarks (`--tests`).
if [ "$tests" = "1" ]; then
  packages+=(libgtest-dev libgmock-dev libbenchmark-dev python3-pytest python3-matplotlib python3-vtk9)
fi

# Only for the benchmark report (bench/run_report.sh): the FreeFEM baseline and MP4 encoding.
if [ "${SHOAL_BENCH_DEPS:-0}" = "1" ]; then
  packages+=(freefem++ ffmpeg)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${#missing[@]} packages: ${missing[*]}"
  $SUDO apt-get -o DPkg::Lock::Timeout=600 update -q
  $SUDO apt-get -o DPkg::Lock::Timeout=600 install -y -q --no-install-recommends "${missing[@]}"
else
  echo "setup: all ${#packages[@]} packages already installed"
fi

# Make OpenBLAS (OpenMP flavour) the BLAS/LAPACK that CHOLMOD loads.
for alt in libblas.so.3-x86_64-linux-gnu liblapack.so.3-x86_64-linux-gnu; do
  cand=$(update-alternatives --list "$alt" 2>/dev/null | grep openblas-openmp | head -n1 || true)
  [ -n "$cand" ] && $SUDO update-alternatives --set "$alt" "$cand" >/dev/null
done

if [ "${SHOAL_SKIP_BUILD:-0}" = "1" ]; then exit 0; fi

cd "$here"
if [ "$tests" = "1" ]; then
  with_tests="-DSHOAL_BUILD_TESTS=ON -DSHOAL_BUILD_BENCH=ON"
else
  with_tests="-DSHOAL_BUILD_TESTS=OFF -DSHOAL_BUILD_BENCH=OFF"
fi
# shellcheck disable=SC2086
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=${SHOAL_BUILD_TYPE:-Release} $with_tests ${SHOAL_CMAKE_ARGS:-}
if [ "$tests" = "1" ]; then
  cmake --build "$build_dir" -j "$(nproc)"
else
  cmake --build "$build_dir" -j "$(nproc)" --target shoal
fi

#!/usr/bin/env bash
# Set up a fresh Debian 12 machine for slump, build it, and run it.
#
#   bash scripts/setup.sh run    install, build, run the main job
#   bash scripts/setup.sh test   install, build, run the whole ctest suite
#   bash scripts/setup.sh build  install and build only
#
# Idempotent: installed packages and an up-to-date build are skipped.
# Environment: SLUMP_BUILD_DIR (default build), SLUMP_JOBS (default nproc).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${SLUMP_BUILD_DIR:-$here/build}"
jobs="${SLUMP_JOBS:-$(nproc)}"
mode="${1:-run}"

packages=(
  build-essential cmake
  libdeal.ii-dev      # deal.II 9.4.1 with Trilinos, p4est, METIS, MPI
  openmpi-bin         # mpirun for the parallel runs and tests
  libeigen3-dev libmetis-dev libgtest-dev
  libopenblas0-serial # 1.5-3x faster sparse direct solves than ref. BLAS
  python3 python3-matplotlib python3-numpy
  python3-distributed python3-dask  # Dask: the study driver's engine
)

install_packages() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" \
      || missing+=("$p")
  done
  if ((${#missing[@]})); then
    echo "setup: installing ${missing[*]}"
    local sudo=""
    [[ $(id -u) -eq 0 ]] || sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq \
      --no-install-recommends "${missing[@]}"
  fi
}

build_slump() {
  if [[ ! -f "$build/CMakeCache.txt" ]]; then
    cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release
  fi
  cmake --build "$build" -j "$jobs"
}

# Open MPI refuses to run as root without these.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1

case "$mode" in
  build)
    install_packages
    build_slump
    ;;
  run)
    install_packages
    build_slump
    if [[ -x "$build/fem/slump-fem" && -f "$here/parameter_files/column_collapse.prm" ]]; then
      (cd "$here" && "$build/fem/slump-fem" parameter_files/column_collapse.prm)
    else
      "$build/common/slump-theory" "$here/parameter_files/theory.prm"
    fi
    ;;
  test)
    install_packages
    build_slump
    ctest --test-dir "$build" --output-on-failure -j "$jobs"
    ;;
  *)
    echo "usage: $0 run|test|build" >&2
    exit 2
    ;;
esac

#!/usr/bin/env bash
# One-step set-up for a fresh Debian 12 machine (README "Set-up").
#   bash scripts/bootstrap.sh run    install what is missing, build the program and the Python
#                                    module (Release), run `adrcert`
#   bash scripts/bootstrap.sh test   install what is missing, build everything (Release), run
#                                    all tests
#   bash scripts/bootstrap.sh deps   only install what is missing
# Extra CMake arguments can be passed in ADRCERT_CMAKE_ARGS. Installing packages needs root
# (or sudo); nothing is installed when everything is already there.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

mode="${1:-run}"
case "$mode" in
  run|test|deps) ;;
  *) echo "usage: bash scripts/bootstrap.sh run|test|deps" >&2; exit 2 ;;
esac

packages=(cmake make g++ pkg-config
          libeigen3-dev libnlopt-dev libnlopt-cxx-dev
          libgtest-dev libbenchmark-dev libcli11-dev nlohmann-json3-dev libboost-dev
          libsdp-dev libdsdp-dev liblapack-dev libblas-dev
          pybind11-dev python3-dev python3-numpy python3-pytest python3-distributed python3-tqdm
          python3-matplotlib python3-venv python3-pip python3-setuptools python3-wheel
          python3-mypy chromium)
# shellcheck source=scripts/ensure_packages.sh
source scripts/ensure_packages.sh
ensure_packages "${packages[@]}"
[ "$mode" = deps ] && exit 0

jobs="$(nproc 2>/dev/null || echo 2)"
# Configure's own messages (what was found, what is left out) are shown.
# shellcheck disable=SC2086
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release ${ADRCERT_CMAKE_ARGS:-}

if [ "$mode" = run ]; then
  cmake --build build -j "$jobs" --target adrcert_cli adrcert_python
  exec build/bin/adrcert
else
  cmake --build build -j "$jobs"
  cd build && exec ctest --output-on-failure -j "$jobs"
fi

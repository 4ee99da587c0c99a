#!/usr/bin/env bash
# Fuzzes the scenario reader (tests/fuzz/scenario_fuzz.cc) with clang's libFuzzer.
#   bash scripts/fuzz.sh [SECONDS]               default 60; installs clang-16 and libfuzzer-16-dev
#   bash scripts/fuzz.sh --with-tests [SECONDS]  first builds the CLI and the tests in the same
#                                                tree and runs the fast tests (ctest -LE slow)
#                                                under the sanitizers (what CI does: one
#                                                sanitized build of the library serves both)
# Builds into build-fuzz/ (the library with ASan, UBSan and coverage instrumentation),
# seeds the corpus with notebooks-data/scenarios/, uses the schema dictionary, fuzzes with
# one worker per core for SECONDS of wall time, and fails
# (exit ≠ 0) on any crash, uncaught exception, timeout (10 s per input), leak or input
# needing more than 2 GB. Findings are written to build-fuzz/findings/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
usage() { echo "usage: bash scripts/fuzz.sh [--with-tests] [SECONDS]" >&2; exit 2; }
with_tests=0
if [ "${1:-}" = "--with-tests" ]; then with_tests=1; shift; fi
seconds="${1:-60}"
[ $# -le 1 ] || usage
case "$seconds" in ''|*[!0-9]*) usage ;; esac
# shellcheck source=scripts/ensure_packages.sh
source scripts/ensure_packages.sh
# libclang-rt-16-dev: the ASan/UBSan runtimes (only recommended by clang-16, so a minimal
# install lacks them and the link fails with "cannot find libclang_rt.asan").
ensure_packages clang-16 libfuzzer-16-dev libclang-rt-16-dev cmake make libeigen3-dev libnlopt-dev \
  libnlopt-cxx-dev nlohmann-json3-dev libboost-dev libdsdp-dev liblapack-dev libblas-dev
# The tests' own packages (GoogleTest, CLI11, CSDP): the README's set-up.
[ "$with_tests" = 0 ] || bash scripts/bootstrap.sh deps

jobs="$(nproc 2>/dev/null || echo 2)"
on_off=OFF
[ "$with_tests" = 0 ] || on_off=ON
# shellcheck disable=SC2086
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1 -gline-tables-only" \
  -DCMAKE_CXX_COMPILER=clang++-16 -DADRCERT_BUILD_FUZZ=ON -DADRCERT_BUILD_BENCHMARKS=OFF \
  -DADRCERT_BUILD_CLI="$on_off" -DADRCERT_BUILD_TESTS="$on_off" ${ADRCERT_CMAKE_ARGS:-} >/dev/null
if [ "$with_tests" = 1 ]; then
  cmake --build build-fuzz -j "$jobs"
  # Any sanitizer finding aborts its test.
  (cd build-fuzz && ctest -LE slow -j "$jobs" --output-on-failure)
else
  cmake --build build-fuzz -j "$jobs" --target adrcert_scenario_fuzz
fi

# The corpus grows in build-fuzz/corpus; the shipped scenarios are the seeds.
mkdir -p build-fuzz/corpus build-fuzz/findings
find notebooks-data/scenarios -name '*.json' -exec cp {} build-fuzz/corpus/ \;
# One worker per core (libFuzzer's fork mode). Fork mode skips timeouts and out-of-memory
# inputs by default: the -ignore_* flags make every kind of finding stop the run with exit ≠ 0.
build-fuzz/bin/adrcert_scenario_fuzz build-fuzz/corpus -fork="$jobs" \
  -ignore_crashes=0 -ignore_timeouts=0 -ignore_ooms=0 \
  -dict=tests/fuzz/scenario.dict -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
  -max_len=8192 -artifact_prefix=build-fuzz/findings/ -print_final_stats=1 2>&1 |
  tee build-fuzz/fuzz.log
# The workers' last status line: executions, coverage, corpus, findings.
echo "fuzz: $(grep -E '^#[0-9]+: ' build-fuzz/fuzz.log | tail -n 1)"

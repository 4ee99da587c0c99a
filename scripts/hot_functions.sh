#!/usr/bin/env bash
# Writes the functions a program runs for its usual jobs, in the order it first runs them, one
# linker symbol per line: the symbol ordering file with which the adrcert program is linked
# (cmake/StaticCli.cmake, apps/CMakeLists.txt). The profile is callgrind's (exact: every
# function that ran, not a sample), of the first, unordered link.
#   bash scripts/hot_functions.sh PROGRAM OUT
# Without valgrind OUT is left empty and the program is linked unordered.
set -euo pipefail
program="$1"
out="$2"
: >"$out.tmp"
if ! command -v valgrind >/dev/null; then
  echo "hot_functions: valgrind not found; the program's functions stay unordered" >&2
  mv "$out.tmp" "$out"
  exit 0
fi
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
# The default job first (the README's command), then the other jobs on the built-in scenario.
i=0
for job in "bandwidth" "certify" "bandwidth --json" "certify --json"; do
  i=$((i + 1))
  # shellcheck disable=SC2086
  valgrind --tool=callgrind --demangle=no --dump-instr=no --compress-strings=no \
    --callgrind-out-file="$dir/cg.$i" "$program" $job >/dev/null 2>"$dir/log.$i" ||
    { cat "$dir/log.$i" >&2; exit 1; }
  # fn= and cfn= lines name every function that ran (callgrind records no other).
  sed -n 's/^c\{0,1\}fn=\(([0-9]*) \)\{0,1\}//p' "$dir/cg.$i" >>"$out.tmp"
done
# First occurrence order; callgrind's "'2" recursion suffixes are not symbol names, nor the
# hex addresses it gives code without one (PLT stubs).
sed "s/'[0-9]*$//" "$out.tmp" | grep -v '^0x' | awk '!seen[$0]++' >"$out.tmp2" || true
mv "$out.tmp2" "$out"
rm -f "$out.tmp"

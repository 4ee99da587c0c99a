#!/usr/bin/env bash
# Re-runs every notebook in notebooks-data/ headlessly; the figures go to
# notebooks-data/figures/ (docs/results.md).
#   bash scripts/run_notebooks.sh           full grids: writes the committed figures and
#                                           stores the executed notebooks (with their
#                                           printed numbers) in place
#   bash scripts/run_notebooks.sh --quick   small grids and short runs, figures to a scratch
#                                           directory (CI's check that no notebook raises)
# Installs what is missing (Debian's python3-matplotlib, python3-pandas, jupyter-nbconvert,
# python3-ipykernel; the module's pybind11, numpy, dask.distributed through bootstrap.sh deps)
# and builds build/bin/adrcert and the package build/python/adrcert/ if needed.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

quick=0
[ "${1:-}" = "--quick" ] && quick=1

packages=(python3-matplotlib python3-pandas python3-nbformat python3-nbclient jupyter-nbconvert python3-ipykernel)
# shellcheck source=scripts/ensure_packages.sh
source scripts/ensure_packages.sh
ensure_packages "${packages[@]}"
bash scripts/bootstrap.sh deps  # the library's and the module's packages (a fresh machine has none)
if [ ! -x build/bin/adrcert ] || ! compgen -G "build/python/adrcert/_core*.so" >/dev/null; then
  # shellcheck disable=SC2086
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release ${ADRCERT_CMAKE_ARGS:-} >/dev/null
  cmake --build build -j "$(nproc 2>/dev/null || echo 2)" --target adrcert_cli adrcert_python
fi

out="$(mktemp -d)"
if [ "$quick" = 1 ]; then
  export ADRCERT_QUICK=1
  export ADRCERT_FIGURES_DIR="$out/figures"
fi
dest="$out"
[ "$quick" = 1 ] || dest=notebooks-data
notebooks=(paper_simulation feasible_bandwidth telescope bounds sampled_loop robust sweep)
for nb in "${notebooks[@]}"; do
  echo "notebook: $nb" >&2
  /usr/bin/python3 -m jupyter nbconvert --to notebook --execute --output-dir "$dest" \
    --ExecutePreprocessor.timeout=1800 "notebooks-data/$nb.ipynb" >/dev/null 2>"$out/$nb.log" || {
    cat "$out/$nb.log" >&2
    echo "notebook $nb failed" >&2
    exit 1
  }
done
echo "notebooks: all ${#notebooks[@]} ran; executed notebooks in $dest" >&2

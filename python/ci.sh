#!/usr/bin/env bash
# CI for the Python package, run from anywhere (CI calls it from the repository root):
#   bash python/ci.sh
# 1. makes or updates the kept virtual environment (python/setup-venv.sh, pinned requirements);
# 2. builds the `tiltpad` CLI the tests compare against (a no-op after .ci/run's first command);
# 3. builds the extension with maturin and installs the package into the venv (`pip install
#    ./python`, without build isolation: maturin comes from the venv's pinned requirements), then
#    `pip install "./python[ross,ensemble]"`, the extras as a user installs them;
# 4. runs the pytest suite (about 1.5 minutes on 2 cores; the long sweeps and the 1000-point
#    scaling benchmark are in python/benches, not here).
# Honours CARGO_TARGET_DIR (default: the repository's target/ and python/target/).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/.." && pwd)"
py="$("$here/setup-venv.sh")"
venv="$(cd "$(dirname "$py")/.." && pwd)"
export PATH="$venv/bin:$PATH"

cargo build --release --quiet --manifest-path "$repo/Cargo.toml" --bin tiltpad
export TILTPAD_CLI="${CARGO_TARGET_DIR:-$repo/target}/release/tiltpad"

python -m pip install --quiet --disable-pip-version-check --no-build-isolation --no-deps --force-reinstall "$here"
# 3b. The extras as the README tells a user to install them ("./python[ross,ensemble]"): pip
#     resolves the extras' requirements from pyproject.toml against the kept environment (and
#     installs what they need that the pinned requirements do not have); test_package.py then
#     checks every extra requirement is met and that ROSS and tiltpad.ross import.
python -m pip install --quiet --disable-pip-version-check --no-build-isolation "$here[ross,ensemble]"

# From the repository root, so that the source folder python/tiltpad (without the compiled
# module) does not shadow the installed package.
cd "$repo"
python -c "import tiltpad, sys; print('tiltpad', tiltpad.__version__, 'from', tiltpad.__file__, file=sys.stderr)"
pytest -q -p no:cacheprovider python/tests
python tests/python/someya_full_film.py --check  # the full-film Byy references of tests/unloaded_pads.rs (its coarse grid, ~10 s)

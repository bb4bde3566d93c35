#!/usr/bin/env bash
# Create or update the Python package's virtual environment; prints its python.
#   python/setup-venv.sh [VENV]   (default: $TILTPAD_PY_VENV or ~/.cache/tiltpad/venv-python)
# Installs python/requirements.txt (pinned) with the test hosts' script, which remembers the
# requirements' hash (idempotent and quick when warm).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
exec "$here/../tests/python/setup-venv.sh" ../../python/requirements.txt "${1:-${TILTPAD_PY_VENV:-$HOME/.cache/tiltpad/venv-python}}"

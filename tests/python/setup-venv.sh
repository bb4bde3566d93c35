#!/usr/bin/env bash
# Create or update a Python virtual environment of test hosts; prints its python.
#   setup-venv.sh [REQUIREMENTS [VENV]]   (default: requirements.txt, ~/.cache/tiltpad/venv)
# Idempotent and quick when warm (the requirements' hash is remembered).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
req="$here/${1:-requirements.txt}"
venv="${2:-${TILTPAD_VENV:-$HOME/.cache/tiltpad/venv}}"
stamp="$venv/.requirements.sha256"
want="$(sha256sum "$req" | cut -d' ' -f1)"
if [[ ! -x "$venv/bin/python" ]]; then
    python3 -m venv "$venv" >&2
fi
if [[ ! -f "$stamp" || "$(cat "$stamp")" != "$want" ]]; then
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r "$req" >&2
    echo "$want" > "$stamp"
fi
echo "$venv/bin/python"

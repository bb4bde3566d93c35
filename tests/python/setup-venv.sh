#!/usr/bin/env bash
# Create or update the Python virtual environment of the test hosts; prints its python.
# Idempotent and quick when warm (the requirements' hash is remembered).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
venv="${TILTPAD_VENV:-$HOME/.cache/tiltpad/venv}"
stamp="$venv/.requirements.sha256"
want="$(sha256sum "$here/requirements.txt" | cut -d' ' -f1)"
if [[ ! -x "$venv/bin/python" ]]; then
    python3 -m venv "$venv" >&2
fi
if [[ ! -f "$stamp" || "$(cat "$stamp")" != "$want" ]]; then
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r "$here/requirements.txt" >&2
    echo "$want" > "$stamp"
fi
echo "$venv/bin/python"

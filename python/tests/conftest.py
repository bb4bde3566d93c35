"""Shared fixtures: the repository's examples and the `tiltpad` CLI, the independent path to the
same core that the Python results are checked against (never numbers pasted from our output)."""

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
EXAMPLES = REPO / "examples"


def _cli() -> str | None:
    # TILTPAD_CLI first (ci.sh sets it to the binary it just built), then the usual targets.
    candidates = [os.environ.get("TILTPAD_CLI")]
    target = os.environ.get("CARGO_TARGET_DIR")
    if target:
        candidates.append(str(Path(target) / "release" / "tiltpad"))
    candidates += [str(REPO / "target" / "release" / "tiltpad"), shutil.which("tiltpad")]
    for c in candidates:
        if c and Path(c).is_file() and os.access(c, os.X_OK):
            return c
    return None


@pytest.fixture(scope="session")
def cli():
    """Run the CLI: cli(args...) -> CompletedProcess (text)."""
    exe = _cli()
    if exe is None:
        pytest.skip("the tiltpad CLI is not built (python/ci.sh builds it; or set TILTPAD_CLI)")

    def run(*args, check=True):
        p = subprocess.run([exe, *map(str, args)], capture_output=True, text=True, cwd=REPO)
        if check and p.returncode != 0:
            raise AssertionError(f"tiltpad {' '.join(map(str, args))} failed ({p.returncode}): {p.stderr}")
        return p

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    return lambda *args: json.loads(cli(*args).stdout)


def example(name: str) -> Path:
    return EXAMPLES / name

#!/usr/bin/env python
"""Run ROSS HEAD's fluid-film TEHD solver on one of its committed fixtures and print ONE JSON
object comparing ROSS's fresh run, the fixture's committed outputs and (optionally) tiltpad.

ROSS HEAD's solver (``ross.bearings.fluid_film.driver.run_case``) is not in a released
ross-rotordynamics; it needs a checkout of the ROSS repository (petrobras/ross) and numpy and
numba only. The script imports the solver package straight from the checkout, without ROSS's
top-level ``ross/__init__.py`` (which pulls in plotting and units packages the solver does not
use).

Usage:
    python tests/python/ross/ross_head_fixture.py ROSS_CHECKOUT [--case tilt_5pad_full]
                                                  [--tiltpad PATH/TO/tiltpad --example FILE.json]
                                                  [--no-run]

    ROSS_CHECKOUT   a directory holding ross/bearings/fluid_film/ and ross/tests/data/fluid_film/
                    (e.g. `git archive HEAD ross/bearings/fluid_film ross/tests/data/fluid_film`
                    of the repository, extracted)
    --no-run        only read the fixture's committed outputs (fast; the fixture is ROSS's own
                    regression record of that solver, pinned by its tests at rtol 1e-4)

Requirements: numpy, numba (any recent; ROSS's CI pins none). tilt_5pad_full is one of ROSS's two
slowest fixtures (its test skips it unless ROSS_FLUID_FILM_SLOW is set).

FRAMES: ROSS's load is along -y (journal displaced to -y), pads at 54, 126, 198, 270, 342 deg
from +x, rotation from +x to +y. tiltpad's X is along the load: ROSS angle = 270 deg + tiltpad
angle, and K_XX(tiltpad) = kyy(ROSS), K_YY = kxx, B_XX = cyy, B_YY = cxx. ROSS's eccentricity is
e / radial_clearance, its radial_clearance the assembled clearance Cb.
"""

import argparse
import importlib
import json
import subprocess
import sys
import time
import types
from pathlib import Path


def import_solver(checkout: Path):
    """ross.bearings.fluid_film from the checkout, bypassing ross/__init__.py."""
    for name, sub in (("ross", "ross"), ("ross.bearings", "ross/bearings")):
        if name not in sys.modules:
            m = types.ModuleType(name)
            m.__path__ = [str(checkout / sub)]
            sys.modules[name] = m
    return importlib.import_module("ross.bearings.fluid_film.driver")


def first(v):
    while isinstance(v, list):
        v = v[0]
    return v


def summary(out):
    """The compared figures of a ROSS output dict, in tiltpad's frame."""
    return {
        "eccentricity_over_cb": first(out["eccentricity"]),
        "kxx": first(out["kyy"]),
        "kyy": first(out["kxx"]),
        "bxx": first(out["cyy"]),
        "byy": first(out["cxx"]),
        "peak_pad_temperature_c": first(out["tpad_max"]) - 273.15,
        "power_loss_w": first(out["power_loss"]),
        "journal_growth_m": first(out["deform_journal"]),
        "shell_growth_m": first(out["deform_shell"]),
        "journal_temperature_c": first(out["journal_temperature_output"]) - 273.15,
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("checkout", type=Path)
    ap.add_argument("--case", default="tilt_5pad_full")
    ap.add_argument("--no-run", action="store_true")
    ap.add_argument("--tiltpad")
    ap.add_argument("--example")
    a = ap.parse_args()
    doc = json.loads((a.checkout / "ross/tests/data/fluid_film" / f"{a.case}.json").read_text())
    result = {"case": a.case, "fixture": summary(doc["outputs"])}
    if not a.no_run:
        driver = import_solver(a.checkout)
        t0 = time.time()
        out = driver.run_case(**doc["inputs"])
        result["ross_run"] = summary(out)
        result["ross_seconds"] = time.time() - t0
    if a.tiltpad and a.example:
        run = subprocess.run([a.tiltpad, "coefficients", a.example, "--format", "json"], capture_output=True, text=True)
        run.check_returncode()
        d = json.loads(run.stdout)
        e = d["equilibrium"]
        cfg = json.loads(Path(a.example).read_text())
        cb = cfg["pad_clearance"] * (1 - cfg["pads"]["preload"])
        sync = next(c for c in d["coefficients"] if c["frequency_ratio"] == 1.0)
        tp = {
            "eccentricity_over_cb": (e["x"] ** 2 + e["y"] ** 2) ** 0.5 / cb,
            "kxx": sync["stiffness"][0][0],
            "kyy": sync["stiffness"][1][1],
            "bxx": sync["damping"][0][0],
            "byy": sync["damping"][1][1],
            "peak_pad_temperature_c": max(p["pad_max_temperature"] for p in e["pads"]),
            "power_loss_w": e["power_loss"],
            "journal_growth_m": e.get("journal_growth"),
            "shell_growth_m": e.get("shell_growth"),
            "journal_temperature_c": e.get("journal_temperature"),
        }
        result["tiltpad"] = tp
        ref = result.get("ross_run", result["fixture"])
        result["tiltpad_vs_ross"] = {
            k: (tp[k] - ref[k] if k.endswith("_c") else tp[k] / ref[k] - 1.0)
            for k in tp
            if tp[k] is not None and ref.get(k)
        }
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()

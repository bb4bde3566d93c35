"""The journal FMU's Model Exchange in fmpy: simulate_fmu(fmi_type="ModelExchange") with fmpy's
CVode solver (BDF, rtol 1e-8) against the same FMU's co-simulation (its own Rosenbrock
integrator at rtol 1e-9), FMI 2 and FMI 3, and the film-limit event ending a run. Run by
tests/fmu_fmpy.rs; exits non-zero with a message on failure.

usage: fmpy_model_exchange.py TILTPAD_BINARY FMU_LIBRARY EXAMPLES_DIR WORK_DIR
"""
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

tiltpad, library, examples, work = sys.argv[1], sys.argv[2], Path(sys.argv[3]), Path(sys.argv[4])
work.mkdir(parents=True, exist_ok=True)
config = examples / "five-pad-lbp.json"
failures = []

# An unbalance whose orbit is a visible fraction of the clearance (about 0.1 Cp), over 0.03 s
# (3.5 revolutions at 7000 rpm: the start transient and the forced orbit).
UNBALANCE = 2e-3
STOP = 0.03
INTERVAL = 1e-4
OUTPUTS = ["journal_x", "journal_y"]


def check(name, ok, detail):
    print(f"{'ok  ' if ok else 'FAIL'} {name}: {detail}", flush=True)
    if not ok:
        failures.append(name)


def package(version):
    out = work / f"journal{version}.fmu"
    subprocess.run([tiltpad, "fmu", str(config), "--coupling", "journal", "--fmi-version", str(version),
                    "--out", str(out), "--library", library], check=True, capture_output=True)
    return str(out)


def run(path, fmi_type, **kw):
    start = time.perf_counter()
    r = simulate_fmu(path, fmi_type=fmi_type, stop_time=STOP, output_interval=INTERVAL, output=OUTPUTS, **kw)
    return r, time.perf_counter() - start


for version in (2, 3):
    path = package(version)
    problems = validate_fmu(path)
    check(f"validate_fmu journal FMI {version} with Model Exchange", problems == [], problems or "no problems")

    cs, cs_seconds = run(path, "CoSimulation", start_values={"unbalance": UNBALANCE, "relative_tolerance": 1e-9})
    me, me_seconds = run(path, "ModelExchange", solver="CVode", relative_tolerance=1e-8,
                         start_values={"unbalance": UNBALANCE})
    # The orbit's size: the larger extent of the co-simulation's journal centre path.
    size = max(np.ptp(cs["journal_x"]), np.ptp(cs["journal_y"]))
    # ME output rows at the co-simulation's communication points (both on the same grid).
    xi = np.interp(cs["time"], me["time"], me["journal_x"])
    yi = np.interp(cs["time"], me["time"], me["journal_y"])
    gap = np.max(np.hypot(xi - cs["journal_x"], yi - cs["journal_y"]))
    reached = me["time"][-1]
    check(f"FMI {version} Model Exchange runs to the stop time", abs(reached - STOP) < 1e-9, f"reached t = {reached} s")
    check(f"FMI {version} orbit size visible", size > 0.05 * 112e-6, f"{size:.4e} m = {size / 112e-6:.3f} Cp")
    check(f"FMI {version} Model Exchange (CVode, rtol 1e-8) vs co-simulation",
          gap <= 1e-3 * size,
          f"largest distance {gap:.3e} m = {gap / size:.2e} of the orbit size "
          f"(ME {me_seconds:.1f} s, CS {cs_seconds:.1f} s wall clock)")

    # The film-limit event: a huge unbalance drives the journal into the pads; CVode's root
    # finding stops at the event indicator's zero and the FMU ends the simulation there.
    limit, _ = run(path, "ModelExchange", solver="CVode", relative_tolerance=1e-6,
                   start_values={"unbalance": 2e-2, "min_film_fraction": 0.15})
    ended = limit["time"][-1]
    check(f"FMI {version} the film limit ends the Model Exchange run early", ended < STOP - INTERVAL,
          f"ended at t = {ended:.5f} s of {STOP} s")

if failures:
    print(f"FAILED: {failures}")
    sys.exit(1)
print("all fmpy Model Exchange checks passed")

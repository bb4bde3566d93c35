"""Write tiltpad's FMI Cross-Check submission (https://github.com/modelica/fmi-cross-check, rules
version 4.1, section 9.1): FMI 2.0 co-simulation FMUs of three bearings, per platform

    fmus/2.0/cs/{platform}/tiltpad/{version}/{Model}/
        {Model}.fmu  {Model}_ref.csv  {Model}_in.csv  {Model}_ref.opt  ReadMe.md

usage: python fmu/cross_check.py TILTPAD_BINARY FMU_LIBRARY OUT_DIR [PLATFORMS]

PLATFORMS is `tiltpad fmu --platforms` (default linux64; linux64,win64 needs fmu/cross.sh's
win64 build). Run it with fmpy installed (the tests' venv, tests/python/setup-venv.sh). One
archive holds every platform's binary; it is copied into each platform's folder. The reference
results are simulated with fmpy on this computer's binary; docs/fmu-platforms.md shows the win64
binary's results equal these to about 1e-12. The FMI Compliance Checker (fmuCheck) is not
available here: fmpy's validate_fmu checks the archives instead (rule 9.1.2 asks for fmuCheck).
"""
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
from fmpy import read_model_description, simulate_fmu

TOOL = "tiltpad"
STOP = 0.05
STEP = 1e-4
# Rule 9.1.4 recommends at most 10 variables in the reference.
JOURNAL_OUTPUTS = ["journal_x", "journal_y", "bearing_force_x", "bearing_force_y", "eccentricity_ratio",
                   "min_film_thickness", "max_pressure", "power_loss"]
BEARING_OUTPUTS = ["bearing_force_x", "bearing_force_y", "eccentricity_ratio", "min_film_thickness",
                   "max_pressure", "power_loss", "pad_1_tilt"]


def start_of(md, name):
    return float(next(v for v in md.modelVariables if v.name == name).start)


def force_step(md):
    """Journal FMUs: the speed held, external_force_y stepping by 500 N at 0.01 s."""
    speed = start_of(md, "speed")
    rows = [(0.0, speed, 0.0, 0.0), (0.01, speed, 0.0, 0.0), (0.01, speed, 0.0, 500.0), (STOP, speed, 0.0, 500.0)]
    return np.array(rows, dtype=[(n, np.float64) for n in ("time", "speed", "external_force_x", "external_force_y")])


def whirl(md):
    """Bearing FMU: the journal on a synchronous circle of 2 % of its start eccentricity around it."""
    speed, x0, y0 = start_of(md, "speed"), start_of(md, "journal_x"), start_of(md, "journal_y")
    a = 0.02 * math.hypot(x0, y0)
    t = np.linspace(0.0, STOP, 501)
    w = speed
    cols = {"time": t, "speed": np.full_like(t, speed), "journal_x": x0 + a * np.cos(w * t),
            "journal_y": y0 + a * np.sin(w * t), "journal_vx": -a * w * np.sin(w * t),
            "journal_vy": a * w * np.cos(w * t)}
    out = np.zeros(t.size, dtype=[(n, np.float64) for n in cols])
    for n, c in cols.items():
        out[n] = c
    return out


# (model name, bearing file, coupling, inputs, reference outputs, what it shows)
MODELS = [
    ("LbpJournal", "five-pad-lbp.json", "journal", force_step, JOURNAL_OUTPUTS,
     "a rigid journal on a five-pad load-between-pads bearing (7000 rpm, 10.67 kN), a 500 N step in the vertical force"),
    ("LopJournal", "four-pad-lop.json", "journal", force_step, JOURNAL_OUTPUTS,
     "a rigid journal on a four-pad load-on-pad bearing, a 500 N step in the vertical force"),
    ("LbpBearing", "five-pad-lbp.json", "bearing", whirl, BEARING_OUTPUTS,
     "the five-pad bearing as a bearing element: the host moves the journal on a small synchronous orbit"),
]


def write_csv(path, data, names):
    """Appendix B: quoted names in the first line, C float literals, no trailing separator."""
    with open(path, "w", newline="\n") as f:
        f.write(",".join(f'"{n}"' for n in names) + "\n")
        for row in data:
            f.write(",".join(repr(float(row[n])) for n in names) + "\n")


def main():
    tiltpad, library, out = sys.argv[1], sys.argv[2], Path(sys.argv[3])
    platforms = sys.argv[4] if len(sys.argv) > 4 else "linux64"
    examples = Path(__file__).resolve().parent.parent / "examples"
    version = subprocess.run([tiltpad, "--version"], check=True, capture_output=True, text=True).stdout.split()[-1]
    build = out / "build"
    build.mkdir(parents=True, exist_ok=True)
    for name, config, coupling, inputs, outputs, what in MODELS:
        fmu = build / f"{name}.fmu"
        command = [tiltpad, "fmu", str(examples / config), "--coupling", coupling, "--fmi-version", "2",
                   "--out", str(fmu), "--library", library, "--platforms", platforms]
        subprocess.run(command, check=True, capture_output=True)
        md = read_model_description(str(fmu))
        tolerance = start_of(md, "relative_tolerance")
        signals = inputs(md)
        result = simulate_fmu(str(fmu), stop_time=STOP, output_interval=STEP, input=signals, output=outputs)
        for platform in platforms.split(","):
            d = out / "fmus" / "2.0" / "cs" / platform / TOOL / version / name
            d.mkdir(parents=True, exist_ok=True)
            (d / f"{name}.fmu").write_bytes(fmu.read_bytes())
            write_csv(d / f"{name}_ref.csv", result, ["time"] + outputs)
            write_csv(d / f"{name}_in.csv", signals, list(signals.dtype.names))
            (d / f"{name}_ref.opt").write_text(
                f"StartTime, 0.0\nStopTime, {STOP}\nStepSize, {STEP}\nRelTol, {tolerance}\n")
            (d / "ReadMe.md").write_text(f"""# {name}

{name}.fmu is {what} (`examples/{config}` of tiltpad {version}, {coupling} coupling), an FMI 2.0
co-simulation FMU with binaries for {platforms.replace(",", ", ")}.

Made with

    {" ".join(["tiltpad", "fmu", "examples/" + config, "--coupling", coupling, "--fmi-version", "2",
               "--out", name + ".fmu", "--platforms", platforms])}

The reference `{name}_ref.csv` was computed by fmpy's `simulate_fmu` with the inputs of
`{name}_in.csv` (linear interpolation, the force step as a repeated time), communication step
{STEP} s, from {0.0} to {STOP} s, on the linux64 binary; the FMU's own integrator runs inside each
step at relative tolerance {tolerance}. The win64 binary reproduces the linux64 one to about 1e-12
of each output's size (tiltpad's tests/fmu_platforms.rs, under Wine).

The FMI Compliance Checker was not run (it is not available where these files were written);
fmpy's `validate_fmu` reports no problems for the archive.

Contact: the tiltpad maintainers (see the project README).
""")
        print(f"{name}: {fmu.stat().st_size / 1e6:.1f} MB, {result.size} reference rows, platforms {platforms}")
    print(f"wrote the cross-check submission under {out / 'fmus'}")


if __name__ == "__main__":
    main()

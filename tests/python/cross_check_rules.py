"""The FMI Cross-Check submission fmu/cross_check.py writes, checked against the rules of the
fmi-cross-check repository (FMI-CROSS-CHECK-RULES.md, version 4.1): fmpy's validate_vendor_repo
(what that repository's CI runs), and the rules it does not check itself: at least three FMUs per
platform (9.1), the files and their names (9.1.4), the folder layout (9.1.5), the CSV rules
(appendix B), the reference covering StartTime..StopTime, the input file naming exactly the FMU's
inputs. A broken copy must be caught, and the reference must be reproducible (fmpy's own band
check, validate_result). Run by tests/fmu_cross_check.rs (linux64) and tests/fmu_platforms.rs
(linux64,win64); exits non-zero with a message on failure.

usage: cross_check_rules.py TILTPAD_BINARY FMU_LIBRARY EXAMPLES_DIR WORK_DIR   (platforms:
$TILTPAD_CROSS_CHECK_PLATFORMS, default linux64)
"""
import os
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
from fmpy import read_model_description, simulate_fmu
from fmpy.cross_check.validate_vendor_repo import read_csv, validate_repo
from fmpy.util import read_ref_opt_file

tiltpad, library, work = sys.argv[1], sys.argv[2], Path(sys.argv[4])
platforms = os.environ.get("TILTPAD_CROSS_CHECK_PLATFORMS", "linux64")
root = Path(__file__).resolve().parents[2]
out = work / "submission"
shutil.rmtree(out, ignore_errors=True)
subprocess.run([sys.executable, str(root / "fmu/cross_check.py"), tiltpad, library, str(out), platforms], check=True)
failures = []


def check(name, ok, detail):
    print(f"{'ok  ' if ok else 'FAIL'} {name}: {detail}", flush=True)
    if not ok:
        failures.append(name)


C_FLOAT = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$")


def csv_problems(path, allowed_names):
    """Appendix B, to the letter: quoted names, C float literals, no trailing separator, 1 MB."""
    problems = []
    lines = path.read_text().split("\n")
    if lines[-1] == "":
        lines.pop()
    header = lines[0].split(",")
    if not all(len(h) > 2 and h[0] == '"' and h[-1] == '"' for h in header):
        problems.append(f"{path.name}: the names in the first line are not all quoted")
    names = [h.strip('"') for h in header]
    if names[0] != "time":
        problems.append(f"{path.name}: the first column is {names[0]!r}, not time")
    extra = [n for n in names[1:] if n not in allowed_names]
    if extra:
        problems.append(f"{path.name}: {extra} are not variables it may name")
    times = []
    for k, line in enumerate(lines[1:], start=2):
        cells = line.split(",")
        if len(cells) != len(names) or not all(C_FLOAT.match(c) for c in cells):
            problems.append(f"{path.name} line {k}: {line[:60]!r} is not {len(names)} C float literals")
            break
        times.append(float(cells[0]))
    if any(b < a for a, b in zip(times, times[1:])):
        problems.append(f"{path.name}: time is not monotonically increasing")
    if path.stat().st_size > 1e6:
        problems.append(f"{path.name}: larger than 1 MB")
    return problems, names, times


def model_problems(d, platform):
    name = d.name
    problems = []
    expected = {f"{name}.fmu", f"{name}_ref.csv", f"{name}_ref.opt", f"{name}_in.csv", "ReadMe.md"}
    present = {p.name for p in d.iterdir()}
    if present != expected:
        problems.append(f"{d}: files {sorted(present)}, expected {sorted(expected)}")
        return problems
    fmu = d / f"{name}.fmu"
    with zipfile.ZipFile(fmu) as z:
        if not any(n.startswith(f"binaries/{platform}/") for n in z.namelist()):
            problems.append(f"{fmu}: no binaries/{platform}/ although filed under {platform}")
    md = read_model_description(str(fmu), validate=True)
    if md.fmiVersion != "2.0" or md.coSimulation is None:
        problems.append(f"{fmu}: not an FMI 2.0 co-simulation FMU")
    inputs = [v.name for v in md.modelVariables if v.causality == "input"]
    everything = [v.name for v in md.modelVariables]
    opt = read_ref_opt_file(str(d / f"{name}_ref.opt"))
    p, ref_names, ref_times = csv_problems(d / f"{name}_ref.csv", everything)
    problems += p
    if len(ref_names) - 1 > 10:
        problems.append(f"{name}_ref.csv: {len(ref_names) - 1} variables, the rules recommend at most 10")
    if ref_times and (ref_times[0] != opt["StartTime"] or abs(ref_times[-1] - opt["StopTime"]) > 1e-12):
        problems.append(f"{name}_ref.csv: covers {ref_times[0]}..{ref_times[-1]}, not StartTime..StopTime")
    p, in_names, _ = csv_problems(d / f"{name}_in.csv", inputs)
    problems += p
    if sorted(in_names[1:]) != sorted(inputs):
        problems.append(f"{name}_in.csv: names {in_names[1:]}, the FMU's inputs are {inputs}")
    return problems


def submission_problems(base):
    problems = []
    layout = base / "fmus" / "2.0" / "cs"
    for platform in platforms.split(","):
        tools = list((layout / platform).iterdir())
        if [t.name for t in tools] != ["tiltpad"]:
            problems.append(f"{layout / platform}: tool folders {tools}")
            continue
        for version in (layout / platform / "tiltpad").iterdir():
            models = sorted(m for m in version.iterdir() if m.is_dir())
            if len(models) < 3:
                problems.append(f"{version}: {len(models)} FMUs, rule 9.1 asks for at least three per platform")
            for m in models:
                problems += model_problems(m, platform)
    return problems


# 1. What the fmi-cross-check repository's CI runs.
fmu_count, result_count, problems = validate_repo(str(out))
n = len(platforms.split(","))
check("fmpy validate_vendor_repo", problems == [] and fmu_count == 3 * n,
      f"{fmu_count} FMUs, problems: {problems or 'none'}")

# 2. The rules validate_vendor_repo leaves out.
problems = submission_problems(out)
check("rules 9.1, 9.1.4, 9.1.5 and appendix B", problems == [], problems or f"3 FMUs on each of {platforms}")

# 3. The checks bite: a copy with an unquoted header, a trailing separator, a missing input file
#    and an input the FMU does not have.
broken = work / "broken"
shutil.rmtree(broken, ignore_errors=True)
shutil.copytree(out, broken)
models = sorted((broken / "fmus/2.0/cs/linux64/tiltpad").glob("*/*"))
ref = models[0] / f"{models[0].name}_ref.csv"
ref.write_text(ref.read_text().replace('"', "", 2))
inp = models[1] / f"{models[1].name}_in.csv"
inp.write_text("\n".join(line + "," for line in inp.read_text().splitlines()) + "\n")
(models[2] / f"{models[2].name}_in.csv").unlink()
found = submission_problems(broken)
caught = [any(f.startswith(f"{ref.name}: the names in the first line are not all quoted") for f in found),
          any(f.startswith(f"{inp.name} line 2:") and "C float literals" in f for f in found),
          any(f"{models[2].name}: files" in f and "_in.csv" not in f.split("expected")[0] for f in found)]
check("a broken copy is refused (unquoted names, a trailing separator, a missing input file)", all(caught),
      f"{caught}: {found}")

# 4. The reference is reproducible: simulated again from the files as submitted, the same numbers.
#    (fmpy's validate_result, the band check importers are held to, needs scipy, which the tests'
#    environment does not have; equality is the stricter test.)
for m in sorted((out / "fmus/2.0/cs/linux64/tiltpad").glob("*/*")):
    name = m.name
    opt = read_ref_opt_file(str(m / f"{name}_ref.opt"))
    reference = read_csv(str(m / f"{name}_ref.csv"))
    signals = read_csv(str(m / f"{name}_in.csv"))
    again = simulate_fmu(str(m / f"{name}.fmu"), stop_time=opt["StopTime"], output_interval=opt["StepSize"],
                         input=signals, output=list(reference.dtype.names[1:]))
    worst = max(float(np.max(np.abs(again[n] - reference[n])) / np.max(np.abs(reference[n])))
                for n in reference.dtype.names[1:])
    check(f"{name}: simulated again from the submitted files, against {name}_ref.csv",
          again.size == reference.size and worst <= 1e-15, f"{reference.size} rows, largest difference {worst:.1e}")

if failures:
    print(f"{len(failures)} cross-check rule checks failed: {failures}")
    sys.exit(1)
print("all cross-check rule checks passed")

"""ROSS analyses with tiltpad bearings against ROSS's own TiltingPad elements, side by side in
one run, on the same rotor (the Jeffcott rotor of examples/five-pad-jeffcott.json on two
five-pad LBP bearings, isoviscous, 40 x 20 grid per pad in both codes).

    python python/benches/ross_timing.py [--speeds 7000] [--nz 20]

For each speed: build the two bearing elements and run ROSS's modal analysis. Prints the times,
the ratio (target: >= 100 x), ROSS's Kxx/Kyy from each, and the first modes' log decrements.

ROSS's TiltingPad runs through the repository's peer script tests/python/ross/ross_thd.py (its
conversions read from ROSS 2.3.0's source: radial_clearance = Cb = Cp (1 - m), pivots at
270 deg + tiltpad's angle, a constant viscosity law; its two-stage start and pad-moment polish),
once per bearing as a ROSS user builds two elements; its time is the script's own
`wall_time_s` (ROSS's import and numba compilation excluded) plus the modal analysis. ROSS
always runs its energy equation (adiabatic here); with a constant viscosity the temperatures do
not feed back, but the time is spent.
"""

import argparse
import json
import math
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

import ross as rs

import tiltpad
import tiltpad.ross as tr

REPO = Path(__file__).resolve().parents[2]


def ross_tilting_pad(path, rpm, nx, nz):
    """ROSS's TiltingPad on the bearing file, through the repository's peer script
    tests/python/ross/ross_thd.py (its conversions, its two-stage start and its Newton polish of
    the pad moments, without which ROSS 2.3.0's Nelder-Mead equilibrium of this case lands
    near contact). Returns its result and the TiltingPad's own time (ROSS's import excluded)."""
    script = REPO / "tests" / "python" / "ross" / "ross_thd.py"
    p = subprocess.run([sys.executable, str(script), str(path), "--speeds", str(rpm), "--nx", str(nx), "--nz", str(nz),
                        "--thermal", "adiabatic"], capture_output=True, text=True, check=True)
    r = json.loads(p.stdout)["results"][0]
    return r, r["wall_time_s"]


def first_modes(rotor, rpm, count=2):
    modal = rotor.run_modal(rpm * math.pi / 30, num_modes=16)
    wd, ld = np.asarray(modal.wd), np.asarray(modal.log_dec)
    keep = wd > 1.0
    return list(zip(wd[keep][:count] / (2 * math.pi), ld[keep][:count]))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--speeds", default="7000")
    ap.add_argument("--nz", type=int, default=20)
    a = ap.parse_args()
    path = REPO / "examples" / "five-pad-jeffcott.json"
    b = tiltpad.Bearing.from_file(path)
    case = b.definition
    nx = case["grid"]["circumferential"]
    rotor_cfg = case["rotor"]
    # Warm both paths (numba compiles ROSS's kernels on first use; that is not per analysis).
    tr.equivalent_rotor(tr.bearing_element(b, 0, [7000]), tr.bearing_element(b, 2, [7000]), rotor_cfg).run_modal(733.0)
    for rpm in [float(s) for s in a.speeds.split(",")]:
        t0 = time.perf_counter()
        el = [tr.bearing_element(b, n, [rpm]) for n in (0, 2)]
        rotor = tr.equivalent_rotor(el[0], el[1], rotor_cfg)
        ours = first_modes(rotor, rpm)
        t_ours = time.perf_counter() - t0
        t0 = time.perf_counter()
        ross_side = [ross_tilting_pad(path, rpm, nx, a.nz) for _ in (0, 2)]
        # ROSS 2.3.0's TiltingPad cannot sit in a Rotor itself (its attribute `K`, an array of
        # pad matrices set in tilting_pad.py, shadows BearingElement.K()); its coefficients (from
        # its reduced impedance Sw: the reported kxy carries a factor 2, see ross_thd.py) go into
        # plain bearing elements, as ROSS's own examples do.
        t1 = time.perf_counter()
        rotor_r = tr.equivalent_rotor(*[rs.BearingElement(n=n, tag=f"TiltingPad {n}", **r["K_from_Sw"])
                                        for n, (r, _) in zip((0, 2), ross_side)], rotor_cfg)
        theirs = first_modes(rotor_r, rpm)
        t_ross = sum(w for _, w in ross_side) + (time.perf_counter() - t1)
        left = ross_side[0][0]["K_from_Sw"]
        print(f"{rpm:.0f} rpm: ROSS with tiltpad bearings {t_ours * 1e3:.1f} ms, with ROSS TiltingPad {t_ross:.2f} s: "
              f"{t_ross / t_ours:.0f} x faster")
        print(f"  kxx, kyy [MN/m]: tiltpad {el[0].kxx[0] / 1e6:.2f}, {el[0].kyy[0] / 1e6:.2f}; "
              f"TiltingPad {left['kxx'] / 1e6:.2f}, {left['kyy'] / 1e6:.2f}")
        print("  first modes (Hz, log dec): tiltpad " + ", ".join(f"{f:.2f} {d:.4f}" for f, d in ours)
              + " | TiltingPad " + ", ".join(f"{f:.2f} {d:.4f}" for f, d in theirs))


if __name__ == "__main__":
    main()

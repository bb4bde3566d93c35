#!/usr/bin/env python
"""Run ROSS HEAD's fluid-film TEHD solver (ross.bearings.fluid_film.driver.run_case) on Fillon,
Bligoud & Frene (1992)'s four-pad LBP bearing with all of its deformation mechanisms on, and print
one JSON line per speed (in tiltpad's frame, as ross_head_fixture.py's summary).

Usage:
    python tests/python/ross/ross_head_fillon.py ROSS_CHECKOUT [--speeds 1000,2000,3000,4000]
                                                 [--deform pad_mechanical_thermal_shaft_shell_thermal]

ROSS_CHECKOUT as for ross_head_fixture.py (numpy and numba only). The inputs are those of ROSS's
own literature test of this rig (ross/tests/test_fluid_film_literature.py, fillon_bearing: D 100 mm,
L 70 mm, 75 deg pads, offset 0.5, preload 0.47 with Cp 148 um, 10 kN between pads, mu 0.0277 Pa s
at 40 C falling as exp(-0.0341 (T - 40)), rho 860, cp 1951.8, k_oil 0.149, lambda 1, k_pad 50,
convection 73.59 W/(m2 K)), with the remaining solver inputs (materials: steel, E 206.8 GPa,
alpha 1.17e-5 1/K, reference 23.9 C; journal at the mean film temperature; relaxation, Reynolds
numbers) taken from the tilt_5pad_full fixture, and a 24 x 10 film, 10-element pad mesh (ROSS's
literature test uses 40 x 20 with 30 x 20 across film and pad for its slow sweep). About 40 s a
speed.
"""

import argparse
import copy
import json
import math
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import ross_head_fixture as rh  # noqa: E402


def fillon_inputs(template, rpm, deform):
    n = 4
    arr = lambda v: [v] * n  # noqa: E731
    i = copy.deepcopy(template)
    i.update(
        journal_diameter=0.1,
        radial_clearance=148e-6 * (1 - 0.47),
        pad_thickness=0.02,
        pivot_angle=[math.radians(a) for a in (45, 135, 225, 315)],
        pad_arc=arr(math.radians(75)),
        pad_axial_length=arr(0.07),
        preload=arr(0.47),
        offset=arr(0.5),
        frequency=[rpm * 2 * math.pi / 60],
        weight=10000.0,
        fxs_load=0.0,
        fys_load=0.0,
        viscosity1=0.0277,
        temp1=313.15,
        viscosity2=0.0277 * math.exp(-0.0341 * 60),
        temp2=373.15,
        lube_density=860.0,
        lube_cp=1951.8,
        lube_conduct=0.149,
        oil_supply_temperature=313.15,
        hot_oil_lambda=1.0,
        pad_conductivity=50.0,
        edges_convection=73.59,
        pad_convection=arr(73.59),
        environment_convection=73.59,
        oil_flow_v=10 * 3.785411784e-3 / 60,
        deform_type=deform,
        journal_temperature=322.15,
        k_rotate=arr(0),
        track_arc=arr(0.0),
        track_axial_length=arr(0.0),
        track_depth=arr(0.0),
        taper_arc_le=arr(0.0),
        taper_arc_te=arr(0.0),
        taper_depth_le=arr(0.0),
        taper_depth_te=arr(0.0),
        probe_pad_number=[1, 2, 3, 4],
        probe_theta=arr(80),
        r_location=arr(0.000999998),
        xj=0.1,
        yj=-0.3,
        total_e_x_film=24,
        total_e_y_film=10,
        total_e_z_film=10,
        total_e_y_pad=10,
    )
    return i


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("checkout", type=Path)
    ap.add_argument("--speeds", default="1000,2000,3000,4000")
    ap.add_argument("--deform", default="pad_mechanical_thermal_shaft_shell_thermal")
    a = ap.parse_args()
    driver = rh.import_solver(a.checkout)
    doc = json.loads((a.checkout / "ross/tests/data/fluid_film/tilt_5pad_full.json").read_text())
    for rpm in [float(s) for s in a.speeds.split(",")]:
        t0 = time.time()
        out = driver.run_case(**fillon_inputs(doc["inputs"], rpm, a.deform))
        s = rh.summary(out)
        s.update(rpm=rpm, deform=a.deform, seconds=time.time() - t0, non_convergence=out.get("non_convergence"))
        print(json.dumps(s), flush=True)


if __name__ == "__main__":
    main()

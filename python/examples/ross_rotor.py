"""A ROSS rotor on two tiltpad bearings: modes with synchronous and KC coefficients, and the
unbalance response, linear (ROSS) against nonlinear tiltpad bearings inside ROSS's Newmark
integration, at a small and a large unbalance.

    python python/examples/ross_rotor.py [--plot orbit.png]

Prints the first modes against `tiltpad modes` and the steady orbit sizes (about 1 minute).
"""

import argparse
import math
from pathlib import Path

import numpy as np

import tiltpad
import tiltpad.ross as tr

REPO = Path(__file__).resolve().parents[2]
ap = argparse.ArgumentParser()
ap.add_argument("--plot")
a = ap.parse_args()

# 1. Modes of the Jeffcott rotor (first mode at 0.6 x running speed).
b = tiltpad.Bearing.from_file(REPO / "examples" / "five-pad-jeffcott.json")
rpm = 7000.0
w = rpm * math.pi / 30
own = tiltpad.modes(b)
kc_first = own[1]["modes"][0]
for label, ratio in [("synchronous", 1.0), ("KC at the first mode", kc_first["frequency_hz"] * 60 / rpm)]:
    el = [tr.bearing_element(b, n, [6000, 7000, 8000], whirl_ratio=ratio) for n in (0, 2)]
    rotor = tr.equivalent_rotor(el[0], el[1], b.definition["rotor"])
    modal = rotor.run_modal(w, num_modes=12)
    print(f"ROSS, {label}: " + ", ".join(f"{f:.3f} Hz log dec {d:.4f}"
                                          for f, d in zip(modal.wd[:2] / (2 * math.pi), modal.log_dec[:2])))
for m in own:
    print(f"tiltpad modes, {m['model']}: " + ", ".join(f"{x['frequency_hz']:.3f} Hz log dec {x['log_decrement']:.4f}"
                                                      for x in m["modes"][:2]))

# 2. Unbalance response of a rigid rotor (100 kg on two bearings): ROSS linear vs nonlinear.
b = tiltpad.Bearing.from_file(REPO / "examples" / "five-pad-lbp.json")
el = [tr.bearing_element(b, n, [rpm - 100, rpm + 100]) for n in (0, 2)]
rotor = tr.equivalent_rotor(el[0], el[1], {"kind": "rigid", "mass": 50.0})
dt, duration = 2e-5, 0.03
t = np.arange(0.0, duration, dt)
last = t > duration - 2 * 60 / rpm
orbits = {}
for me in (1e-3, 3e-2):
    lin = np.abs(rotor.run_unbalance_response(node=1, unbalance_magnitude=me, unbalance_phase=0.0,
                                              frequency=[w]).forced_resp[:2, 0])
    rhs = tr.nonlinear_bearings(rotor, {0: b, 2: b}, rpm)
    y = rotor.run_time_response(w, tr.unbalance_force(rotor, 1, me, rpm, t), t, method="newmark", add_to_RHS=rhs,
                                **tr.NEWMARK).yout
    amp = (y[last, :2].max(axis=0) - y[last, :2].min(axis=0)) / 2
    orbits[me] = y[:, :2]
    print(f"unbalance {me:g} kg m: ROSS linear x {lin[0] * 1e6:.3f} um, y {lin[1] * 1e6:.3f} um | nonlinear tiltpad "
          f"x {amp[0] * 1e6:.3f} um ({amp[0] / lin[0] - 1:+.1%}), y {amp[1] * 1e6:.3f} um ({amp[1] / lin[1] - 1:+.1%})")
if a.plot:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(9, 4.2))
    for ax, (me, q) in zip(axes, orbits.items()):
        ax.plot(q[:, 0] * 1e6, q[:, 1] * 1e6, lw=0.8)
        ax.set_aspect("equal")
        ax.set_title(f"journal orbit, unbalance {me:g} kg m (ROSS + nonlinear tiltpad)", fontsize=9)
        ax.set_xlabel("x [um]")
        ax.set_ylabel("y [um] (load along -y)")
    fig.tight_layout()
    fig.savefig(a.plot, dpi=110)

"""A nonlinear run-up of a ROSS rotor through its first critical speed on two tiltpad bearings,
in tiltpad's core and through ROSS's Newmark with tiltpad.ross.nonlinear_bearings (issue 23's
third acceptance; python/tests/test_ross_machine.py checks a window of it).

    python python/benches/ross_runup.py [--duration 0.6] [--from-rpm 3000] [--to-rpm 6000]
                                        [--steps 4e-5,2e-5,1e-5] [--unbalance 1e-3]
                                        [--rotor small|compressor]

The rotor of test_ross_machine.py (ROSS elements: a 1 m steel shaft of six elements, 101.6 mm,
a 0.5 m disk at node 3, 210.3 kg) on two copies of examples/five-pad-lbp.json at nodes 0 and 6,
under its weight; the unbalance at the disk; the speed ramped linearly from the static
equilibrium. Prints, for tiltpad's core: process CPU time, real-time factor, evaluations (each
solving both bearings' 10 pads) and Jacobians; for ROSS at each step: CPU time, the bearings'
evaluations, and the largest difference from tiltpad's orbit at the journals and the disk over
each node's peak; and the disk's peak 1x amplitude (per revolution) and its speed on both sides.

``--rotor compressor``: ROSS's compressor example instead (its seals left out, as in
test_ross.py's modes test), bearings at nodes 7 and 48, the unbalance at the disk at node 29.
"""

import argparse
import json
import math
import time
from pathlib import Path

import numpy as np

import ross as rs

import tiltpad
import tiltpad.ross as tr
from tiltpad.core import Simulation

REPO = Path(__file__).resolve().parents[2]
NODES, DISK = (0, 6), 3


def machine_rotor():
    steel = rs.Material(name="steel_issue23", E=211e9, G_s=81.2e9, rho=7810)
    shaft = [rs.ShaftElement(L=1.0 / 6, idl=0.0, odl=0.1016, material=steel, n=i) for i in range(6)]
    disk = [rs.DiskElement.from_geometry(n=DISK, material=steel, width=0.1, i_d=0.1016, o_d=0.5)]
    base = rs.Rotor(shaft, disk, [rs.BearingElement(n=n, kxx=1e8, cxx=0.0) for n in NODES])
    return shaft, disk, base


def compressor_rotor():
    c = rs.compressor_example()
    plain = [x for x in c.bearing_elements if type(x) is rs.BearingElement]
    return c.shaft_elements, c.disk_elements, rs.Rotor(c.shaft_elements, c.disk_elements, plain)


def one_x_per_revolution(time_, angle, x):
    """(speed index, 1x amplitude) of x over each whole revolution."""
    rev = np.floor(angle / (2 * math.pi)).astype(int)
    out = []
    for k in range(rev.min(), rev.max()):
        sel = rev == k
        if sel.sum() < 8:
            continue
        a = np.column_stack([np.ones(sel.sum()), np.cos(angle[sel]), np.sin(angle[sel])])
        c = np.linalg.lstsq(a, x[sel], rcond=None)[0]
        out.append((time_[sel].mean(), math.hypot(c[1], c[2])))
    return np.array(out)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--duration", type=float, default=0.6)
    p.add_argument("--from-rpm", type=float, default=3000.0)
    p.add_argument("--to-rpm", type=float, default=6000.0)
    p.add_argument("--steps", default="4e-5,2e-5,1e-5")
    p.add_argument("--unbalance", type=float, default=1e-3)
    p.add_argument("--rotor", choices=("small", "compressor"), default="small")
    a = p.parse_args()
    global NODES, DISK
    if a.rotor == "compressor":
        NODES, DISK = (7, 48), 29
        shaft, disk, base = compressor_rotor()
    else:
        shaft, disk, base = machine_rotor()
    profile = [(0.0, a.from_rpm), (a.duration, a.to_rpm)]
    exported = tr.rotor(base)
    assert exported["bearing_nodes"] == list(NODES)
    loads = tr.bearing_loads(exported)
    b = tiltpad.Bearing.from_file(REPO / "examples" / "five-pad-lbp.json")
    spec = dict(exported, unbalance=[{"node": DISK, "magnitude": a.unbalance, "phase_deg": 0.0}])
    spec["bearing_nodes"] = list(NODES)
    # tiltpad.simulate(rotor=..., bearings=...) builds exactly this; made here to read its counters.
    sim = Simulation(b, "nonlinear", None, profile, _matrices=json.dumps(spec), _others=[b])
    c0 = time.process_time()
    r = sim.run(a.duration, 2e-5)
    cpu = time.process_time() - c0
    print(f"tiltpad core ({a.rotor} rotor): {a.duration} s simulated ({a.from_rpm:.0f} -> {a.to_rpm:.0f} rpm, unbalance "
          f"{a.unbalance} kg m at node {DISK}) in {cpu:.2f} s CPU: real-time factor {a.duration / cpu:.3f}, "
          f"{sim.evaluations} evaluations")
    speed = lambda tt: tr.speed_at(profile, tt)
    bode = one_x_per_revolution(r.time, r.angle, r[f"node{DISK}_x"])
    i = int(np.argmax(bode[:, 1]))
    print(f"  disk 1x peak (x): {bode[i, 1] * 1e6:.2f} um at {speed(bode[i, 0]):.0f} rpm")
    mid = 0.5 * (a.from_rpm + a.to_rpm)
    el = [tr.bearing_element(b, n, [mid], load=loads[n]) for n in NODES]
    rotor = rs.Rotor(shaft, disk, el)
    for dt in [float(s) for s in a.steps.split(",")]:
        t = np.arange(0.0, a.duration + 0.5 * dt, dt)
        force = tr.unbalance_force(rotor, DISK, a.unbalance, None, t, phase=-math.pi / 2, speed_profile=profile)
        rhs = tr.nonlinear_bearings(rotor, {n: b for n in NODES}, load=loads, speed_profile=profile)
        c0 = time.process_time()
        y = rotor.run_time_response(speed(t) * math.pi / 30.0, force, t, method="newmark", add_to_RHS=rhs,
                                    Ksdt=np.zeros((rotor.ndof, rotor.ndof)), **tr.NEWMARK).yout
        cpu = time.process_time() - c0
        evals = sum(e.evaluations for e, _, _ in rhs.elements.values())
        worst = {}
        for n in (*NODES, DISK):
            ours = np.column_stack([r[f"node{n}_x"] - r[f"node{n}_x"][0], r[f"node{n}_y"] - r[f"node{n}_y"][0]])
            theirs = np.column_stack([np.interp(r.time, t, -y[:, 6 * n + 1]), np.interp(r.time, t, y[:, 6 * n])])
            worst[n] = np.abs(theirs - ours).max() / np.abs(ours).max()
        bx = one_x_per_revolution(r.time, r.angle, np.interp(r.time, t, -y[:, 6 * DISK + 1]))
        j = int(np.argmax(bx[:, 1]))
        print(f"ROSS Newmark dt {dt:g} s: {len(t) - 1} steps in {cpu:.1f} s CPU (real-time factor "
              f"{a.duration / cpu:.4f}), {evals} bearing evaluations; largest difference over the peak: "
              + ", ".join(f"node {n} {100 * v:.2f} %" for n, v in worst.items())
              + f"; disk 1x peak {bx[j, 1] * 1e6:.2f} um at {speed(bx[j, 0]):.0f} rpm")


if __name__ == "__main__":
    main()

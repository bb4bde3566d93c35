"""ROSS's compressor example on two tiltpad bearings: the KC model's steady unbalance response in
tiltpad's time domain against ROSS's run_unbalance_response with KC coefficients at Λ = 1 (issue
23's second acceptance on the compressor itself; python/tests/test_ross_machine.py checks the
same on a smaller ROSS rotor, this one taking minutes).

    python python/benches/ross_compressor_kc.py [--duration 0.5] [--rpm 7000] [--node 29]

The rotor of test_ross.py's compressor modes test (ROSS's compressor_example, its seals left
out) exported by tiltpad.ross.rotor onto two copies of examples/five-pad-lbp.json at nodes 7 and
48 under its weight; an unbalance of 1e-4 kg m at a disk node. Prints the process CPU time of
the time domain and, for windows of 10 revolutions ending at several times, the relative
difference of the 1x phasors (x, y at both bearings and the unbalance node) from ROSS's.
"""

import argparse
import math
import time
from pathlib import Path

import numpy as np

import ross as rs

import tiltpad
import tiltpad.ross as tr

REPO = Path(__file__).resolve().parents[2]


def one_x(r, column, end, revolutions, rpm):
    sel = (r.time > end - revolutions * 60.0 / rpm - 1e-12) & (r.time <= end + 1e-12)
    phi = r.angle[sel]
    a = np.column_stack([np.ones(sel.sum()), np.cos(phi), np.sin(phi)])
    c = np.linalg.lstsq(a, r[column][sel], rcond=None)[0]
    return c[1] - 1j * c[2]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--duration", type=float, default=0.5)
    p.add_argument("--rpm", type=float, default=7000.0)
    p.add_argument("--node", type=int, default=29)
    p.add_argument("--unbalance", type=float, default=1e-4)
    a = p.parse_args()
    c = rs.compressor_example()
    plain = [b for b in c.bearing_elements if type(b) is rs.BearingElement]
    base = rs.Rotor(c.shaft_elements, c.disk_elements, plain)
    exported = tr.rotor(base, a.rpm)
    nodes = exported["bearing_nodes"]
    loads = tr.bearing_loads(exported)
    b = tiltpad.Bearing.from_file(REPO / "examples" / "five-pad-lbp.json")
    spec = dict(exported, unbalance=[{"node": a.node, "magnitude": a.unbalance, "phase_deg": 0.0}])
    c0 = time.process_time()
    r = tiltpad.simulate(duration=a.duration, rotor=spec, bearings={n: b for n in nodes}, model="kc",
                         output_interval=5e-5)
    cpu = time.process_time() - c0
    print(f"tiltpad KC time domain, compressor on two five-pad bearings (nodes {nodes}), {a.rpm:.0f} rpm, "
          f"{a.unbalance} kg m at node {a.node}: {a.duration} s in {cpu:.1f} s CPU")
    omega = a.rpm * math.pi / 30.0
    el = [tr.bearing_element(b, n, [a.rpm, 1.01 * a.rpm], whirl_ratio=1.0, load=loads[n]) for n in nodes]
    resp = rs.Rotor(c.shaft_elements, c.disk_elements, el).run_unbalance_response(
        node=a.node, unbalance_magnitude=a.unbalance, unbalance_phase=-math.pi / 2, frequency=[omega]).forced_resp[:, 0]
    ends = [a.duration * f for f in (0.6, 0.8, 1.0)]
    for n in (*nodes, a.node):
        want = np.array([-resp[6 * n + 1], resp[6 * n]])
        for end in ends:
            got = np.array([one_x(r, f"node{n}_{ax}", end, 10, a.rpm) for ax in "xy"])
            rel = np.abs(got - want) / np.abs(want)
            print(f"node {n} (|x|, |y| {np.abs(want)[0] * 1e6:.4f}, {np.abs(want)[1] * 1e6:.4f} um), 10 revolutions "
                  f"to {end:.2f} s: phasor difference {rel[0]:.2e}, {rel[1]:.2e}; amplitude "
                  f"{abs(got[0]) / abs(want[0]) - 1:+.2e}, {abs(got[1]) / abs(want[1]) - 1:+.2e}; phase "
                  f"{math.degrees(np.angle(got[0] / want[0])):+.4f}, {math.degrees(np.angle(got[1] / want[1])):+.4f} deg")


if __name__ == "__main__":
    main()

"""Couple the tiltpad *bearing* FMU to a rotor written here, and compare with the *journal* FMU.

The rotor is a rigid journal of mass m carrying the static load W and an unbalance m_u e at
7000 rpm. Each communication step the script gives the bearing FMU the journal's position and
velocity, reads the film force and its linearisation (fmi2GetDirectionalDerivative: the bearing's
stiffness K and damping C at the current state), and advances the rotor with a linearly implicit
midpoint step, which stays stable at steps far above the explicit limit m / c of the film:

    (m I - h/2 C - h^2/4 K) dv = h (F + D/2 + W + F_u(t + h/2) + h/2 K v),
    v_mid = v + dv/2,   x += h v_mid,   v += dv,

and the bearing FMU moves the journal over the step at v_mid, so that it ends where the rotor
does. D = F - F_prev - K (x - x_prev) - C (v - v_prev) is the change of the force over the last
step that the journal's motion does not explain (the pads' tilts moving inside the FMU), carried
half a step on: without it the coupling is first order (0.70 % of the orbit at 0.1 ms; the
linearly implicit Euler step (m I - h C - h^2 K) dv = h (F + W + F_u + h K v) gave 2.04 %), with
it 0.14 %. The bearing FMU's journal starts each step at the rotor's x and v and accelerates
at dv / h over it (the journal velocity's input derivative, fmi2SetRealInputDerivatives), so
that it ends where the rotor does with the rotor's velocity: a path without the velocity jumps of
the chord at v_mid (`--chord`), which the pads respond to and which cost the FMU's integrator
steps. The journal FMU integrates the same rotor inside the FMU.

    cargo run --release -- fmu examples/five-pad-lbp.json --coupling bearing --fmi-version 2 --out bearing.fmu
    cargo run --release -- fmu examples/five-pad-lbp.json --coupling journal --fmi-version 2 --out journal.fmu
    python examples/fmu_coupling.py bearing.fmu journal.fmu --plot orbit.png

(needs fmpy, numpy and matplotlib: `pip install -r tests/python/requirements.txt`)
"""
import argparse
import time

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
parser.add_argument("bearing_fmu")
parser.add_argument("journal_fmu")
parser.add_argument("--unbalance", type=float, default=2e-3, help="m_u e [kg m]")
parser.add_argument("--duration", type=float, default=0.03, help="simulated time [s]")
parser.add_argument("--step", type=float, default=1e-4, help="communication step of the coupled run [s]")
parser.add_argument("--plot", help="write the orbits to this PNG")
parser.add_argument("--chord", action="store_true",
                    help="move the bearing FMU's journal along the chord at v_mid (no input derivatives)")
parser.add_argument("--model", type=int, default=1,
                    help="the FMUs' BearingModel item: 1 nonlinear (default), 2 KC, 3 synchronous, 4 tabulated")
args = parser.parse_args()


def open_fmu(path, name):
    md = read_model_description(path)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=md.coSimulation.modelIdentifier,
                    instanceName=name)
    fmu.instantiate()
    variables = {v.name: v for v in md.modelVariables}
    return fmu, {n: v.valueReference for n, v in variables.items()}, variables


def start(fmu, refs):
    fmu.setInteger([refs["model"]], [args.model])
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()


# The journal FMU: rotor and bearing in one FMU.
journal, jv, jvars = open_fmu(args.journal_fmu, "journal")
mass = float(jvars["journal_mass"].start)
load = np.array([float(jvars["static_load_x"].start), float(jvars["static_load_y"].start)])
omega = float(jvars["speed"].start)
journal.setReal([jv["unbalance"]], [args.unbalance])
start(journal, jv)
h_out = 1e-4
t_ref, orbit_ref = [], []
for k in range(round(args.duration / h_out)):
    journal.doStep(currentCommunicationPoint=k * h_out, communicationStepSize=h_out)
    t_ref.append((k + 1) * h_out)
    orbit_ref.append(journal.getReal([jv["journal_x"], jv["journal_y"]]))
journal.terminate()
journal.freeInstance()
t_ref, orbit_ref = np.array(t_ref), np.array(orbit_ref)


def coupled(h):
    """The rotor here, the bearing in the FMU, communication step h."""
    bearing, bv, _ = open_fmu(args.bearing_fmu, f"bearing-{h}")
    start(bearing, bv)
    knowns = [bv[n] for n in ("journal_x", "journal_y", "journal_vx", "journal_vy")]
    forces = [bv["bearing_force_x"], bv["bearing_force_y"]]
    x = np.array(bearing.getReal(knowns[:2]))  # starts at the static equilibrium
    v = np.zeros(2)
    times, orbit = [], []
    previous = None
    for k in range(round(args.duration / h)):
        t = k * h
        bearing.setReal(knowns, [*x, *v])
        f = np.array(bearing.getReal(forces))
        jac = np.column_stack([bearing.getDirectionalDerivative(forces, [kn], [1.0]) for kn in knowns])
        stiffness, damping = jac[:, :2], jac[:, 2:]
        drift = np.zeros(2)
        if previous is not None:
            f0, x0, v0 = previous
            drift = f - f0 - stiffness @ (x - x0) - damping @ (v - v0)
        previous = (f.copy(), x.copy(), v.copy())
        phi = omega * (t + 0.5 * h)
        unbalance = args.unbalance * omega**2 * np.array([np.cos(phi), np.sin(phi)])
        a = mass * np.eye(2) - 0.5 * h * damping - 0.25 * h * h * stiffness
        dv = np.linalg.solve(a, h * (f + 0.5 * drift + load + unbalance + 0.5 * h * stiffness @ v))
        v_mid = v + 0.5 * dv
        if args.chord:
            # Over the step the FMU moves the journal from x at v_mid, i.e. exactly to the new x
            # (its velocity jumps at every communication point).
            bearing.setReal(knowns, [*x, *v_mid])
        else:
            # From x at v, accelerating at dv / h (the journal velocity's input derivative): the
            # FMU's journal ends at the new x with the new v, and its path is smooth.
            bearing.setRealInputDerivatives(knowns[2:], [1, 1], list(dv / h))
        bearing.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        x, v = x + h * v_mid, v + dv
        times.append(t + h)
        orbit.append(x.copy())
    bearing.terminate()
    bearing.freeInstance()
    return np.array(times), np.array(orbit)


def distance(times, orbit):
    """Largest distance to the journal FMU's orbit [m]."""
    x = np.interp(t_ref, times, orbit[:, 0])
    y = np.interp(t_ref, times, orbit[:, 1])
    return float(np.max(np.hypot(x - orbit_ref[:, 0], y - orbit_ref[:, 1])))


span = float(np.max(np.ptp(orbit_ref, axis=0)))
results = {}
for h in (args.step, 0.5 * args.step):
    wall = time.perf_counter()
    times, orbit = coupled(h)
    wall = time.perf_counter() - wall
    results[h] = (times, orbit, distance(times, orbit))
    print(f"bearing FMU + rotor here, step {h:.1e} s: largest distance to the journal FMU's orbit "
          f"{results[h][2] * 1e6:.4f} um ({results[h][2] / span:.2%} of the orbit's {span * 1e6:.3f} um); "
          f"{args.duration} s in {wall:.3f} s, real-time factor {args.duration / wall:.2f}")
ratio = results[0.5 * args.step][2] / results[args.step][2]
print(f"halving the step scales the difference by {ratio:.2f} (a first-order coupling: 0.5, second order: 0.25)")

if args.plot:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 6))
    ax.plot(orbit_ref[:, 0] * 1e6, orbit_ref[:, 1] * 1e6, "k-", lw=2, label="journal FMU (rotor inside)")
    times, orbit, _ = results[args.step]
    ax.plot(orbit[:, 0] * 1e6, orbit[:, 1] * 1e6, "C1--", lw=1.2, label=f"bearing FMU + rotor in Python, h = {args.step:g} s")
    ax.set_xlabel("x [um] (load direction)")
    ax.set_ylabel("y [um]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(f"Unbalance orbit at {omega * 30 / np.pi:.0f} rpm, m_u e = {args.unbalance:g} kg m")
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(args.plot, dpi=120)
    print(f"wrote {args.plot}")

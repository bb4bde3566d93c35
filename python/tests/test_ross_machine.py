"""Issue 23's time-domain acceptance on a ROSS rotor on two tiltpad bearings: tiltpad's core
(a rotor of matrices exported by ``tiltpad.ross.rotor``, each bearing with its own film and pads)
against ROSS 2.3.0 on the same rotor.

The rotor. ROSS's ``compressor_example()`` (the modes test in test_ross.py uses it) is here
opt-in (TILTPAD_PY_SLOW=1): its 56 nodes make 448 rotor states, whose dense Jacobian tiltpad's
implicit integrator refactors at every step, and its first bending pair on these bearings is
lightly damped (log dec 0.06-0.08 at 335-349 Hz), so its steady unbalance response needs 0.3 s
simulated: about 60 s of CPU. By default, and for the run-up, a ROSS rotor of
ROSS's own elements with the compressor's topology (two end bearings, a flexible shaft, a disk):
a steel shaft of six Timoshenko elements (1 m, the bearing's journal diameter 101.6 mm, shear,
rotary inertia and gyroscopics on, ROSS's defaults) and a steel disk (0.5 m across, 0.1 m wide) at
mid-span, 210.3 kg, on two copies of examples/five-pad-lbp.json at its end nodes 0 and 6 (the
file unscaled: its journal is the shaft's), loaded by the weight, 1031.3 N each (the file's 10.67
kN load is not used). Its first critical: the synchronous modes at 4200 rpm lie at 4308 and 4476
rpm (log dec 1.74, 1.25), the disk's bending on the films; 7 nodes, 28 lateral DOFs.
"""

import math
import os

import numpy as np
import pytest

import tiltpad
from conftest import example

rs = pytest.importorskip("ross")
import tiltpad.ross as tr  # noqa: E402

BEARING_NODES = (0, 6)
DISK = 3


def machine_rotor():
    """The ROSS rotor of the module docs, with placeholder bearings at nodes 0 and 6 (the export
    drops them: tiltpad bearings take their places) and its shaft and disk for ROSS's own rotor."""
    steel = rs.Material(name="steel_issue23", E=211e9, G_s=81.2e9, rho=7810)
    shaft = [rs.ShaftElement(L=1.0 / 6, idl=0.0, odl=0.1016, material=steel, n=i) for i in range(6)]
    disk = [rs.DiskElement.from_geometry(n=DISK, material=steel, width=0.1, i_d=0.1016, o_d=0.5)]
    base = rs.Rotor(shaft, disk, [rs.BearingElement(n=n, kxx=1e8, cxx=0.0) for n in BEARING_NODES])
    return shaft, disk, base


@pytest.fixture(scope="module")
def machine():
    shaft, disk, base = machine_rotor()
    exported = tr.rotor(base)
    assert exported["bearing_nodes"] == list(BEARING_NODES)
    loads = tr.bearing_loads(exported)
    return shaft, disk, exported, loads, tiltpad.Bearing.from_file(example("five-pad-lbp.json"))


def _with_unbalance(exported, magnitude):
    # tiltpad's unbalance at phase 0 lies along X at angle 0, which is ROSS's -y: ROSS's phase
    # -pi/2 (both rotate from their x towards their y).
    return dict(exported, unbalance=[{"node": DISK, "magnitude": magnitude, "phase_deg": 0.0}])


ROSS_PHASE = -math.pi / 2


def _one_x(r, column, revolutions, rpm):
    """The 1x phasor a - i b of column = c + a cos(phi) + b sin(phi) (phi the rotor angle), fitted
    over the last whole ``revolutions``: Re((a - i b) e^{i phi}) is the column's 1x part."""
    sel = r.time > r.time[-1] - revolutions * 60.0 / rpm - 1e-12
    phi = r.angle[sel]
    a = np.column_stack([np.ones(sel.sum()), np.cos(phi), np.sin(phi)])
    c = np.linalg.lstsq(a, r[column][sel], rcond=None)[0]
    return c[1] - 1j * c[2]


def test_the_kc_steady_unbalance_response_in_the_time_domain_equals_rosss(machine):
    """Acceptance 2: tiltpad's KC model (every pad's tilt kept) in the time domain run to steady
    state at 7000 rpm, its 1x phasors at both bearings and the disk, against ROSS's
    run_unbalance_response with tiltpad.ross.bearing_element coefficients reduced at whirl ratio
    1 (synchronous at the running speed) under the same static loads, at the same speed."""
    shaft, disk, exported, loads, b = machine
    rpm, me = 7000.0, 1e-4
    omega = rpm * math.pi / 30.0
    # 0.3 s: the slowest transient (the first critical pair, ~70 Hz, log dec >= 1.2 at this
    # speed) has decayed to e^-25 of its start; the run takes 0.25 s of CPU.
    r = tiltpad.simulate(duration=0.3, rotor=_with_unbalance(exported, me), bearings={n: b for n in BEARING_NODES},
                         model="kc", output_interval=5e-5)
    el = [tr.bearing_element(b, n, [rpm, 1.01 * rpm], whirl_ratio=1.0, load=loads[n]) for n in BEARING_NODES]
    ross = rs.Rotor(shaft, disk, el).run_unbalance_response(node=DISK, unbalance_magnitude=me,
                                                            unbalance_phase=ROSS_PHASE, frequency=[omega])
    resp = ross.forced_resp[:, 0]
    for n in (*BEARING_NODES, DISK):
        # ROSS's x_R = Re(X_R e^{i Omega t}); tiltpad X = -y_R, Y = x_R.
        want = np.array([-resp[6 * n + 1], resp[6 * n]])
        got = np.array([_one_x(r, f"node{n}_{a}", 10, rpm) for a in "xy"])
        # The acceptance: 0.5 % (amplitude and phase together: the phasors' relative difference).
        # Observed 1.0e-4 at the bearings and 7.4e-5 at the disk (amplitudes within 6.1e-5,
        # phases within 0.0046 deg), a margin of 50: the time domain's tolerance (at rtol 1e-8
        # instead of the default 1e-6 the difference falls to 3.0e-6).
        rel = np.abs(got - want) / np.abs(want)
        assert np.all(rel < 5e-3), (n, got, want, rel)
        # The disk moves about 1 um, the journals 0.3 um (a well-conditioned comparison).
        assert np.all(np.abs(want) > 1e-7)


@pytest.mark.skipif(not os.environ.get("TILTPAD_PY_SLOW"), reason="opt-in (about 60 s): TILTPAD_PY_SLOW=1")
def test_the_compressors_kc_steady_unbalance_response_in_the_time_domain_equals_rosss():
    """Acceptance 2 on ROSS's compressor example itself (the modes test's rotor in test_ross.py:
    its seals left out, two copies of examples/five-pad-lbp.json at nodes 7 and 48 under its
    weight), 1e-4 kg m at the disk at node 29, 7000 rpm: as the test above, opt-in for its
    cost (0.3 s simulated in ~60 s of CPU: 448 rotor states; python/benches/ross_compressor_kc.py
    runs 0.5 s and shows the windows ending at 0.3, 0.4 and 0.5 s agree to 1e-7)."""
    c = rs.compressor_example()
    plain = [x for x in c.bearing_elements if type(x) is rs.BearingElement]
    base = rs.Rotor(c.shaft_elements, c.disk_elements, plain)
    rpm, me, node = 7000.0, 1e-4, 29
    exported = tr.rotor(base, rpm)
    nodes = exported["bearing_nodes"]
    loads = tr.bearing_loads(exported)
    b = tiltpad.Bearing.from_file(example("five-pad-lbp.json"))
    spec = dict(exported, unbalance=[{"node": node, "magnitude": me, "phase_deg": 0.0}])
    r = tiltpad.simulate(duration=0.3, rotor=spec, bearings={n: b for n in nodes}, model="kc", output_interval=5e-5)
    el = [tr.bearing_element(b, n, [rpm, 1.01 * rpm], whirl_ratio=1.0, load=loads[n]) for n in nodes]
    resp = rs.Rotor(c.shaft_elements, c.disk_elements, el).run_unbalance_response(
        node=node, unbalance_magnitude=me, unbalance_phase=ROSS_PHASE, frequency=[rpm * math.pi / 30.0]).forced_resp[:, 0]
    for n in (*nodes, node):
        want = np.array([-resp[6 * n + 1], resp[6 * n]])
        got = np.array([_one_x(r, f"node{n}_{a}", 10, rpm) for a in "xy"])
        # The acceptance, 0.5 %; observed 6.2e-5 at the bearings (0.74-0.88 um) and 3.7e-5 at the
        # disk (1.8-2.0 um): the time domain's tolerance, as on the smaller rotor.
        rel = np.abs(got - want) / np.abs(want)
        assert np.all(rel < 5e-3), (n, got, want, rel)


def _ross_runup(shaft, disk, b, loads, profile, me, dt, rpm_coefficients):
    """ROSS's Newmark through the profile with tiltpad's nonlinear bearings (add_to_RHS), the
    linear bearing elements at ``rpm_coefficients`` in its implicit matrices (subtracted again:
    only the nonlinear remainder is explicit)."""
    el = [tr.bearing_element(b, n, [rpm_coefficients], load=loads[n]) for n in BEARING_NODES]
    rotor = rs.Rotor(shaft, disk, el)
    t = np.arange(0.0, profile[-1][0] + 0.5 * dt, dt)
    force = tr.unbalance_force(rotor, DISK, me, None, t, phase=ROSS_PHASE, speed_profile=profile)
    rhs = tr.nonlinear_bearings(rotor, {n: b for n in BEARING_NODES}, load=loads, speed_profile=profile)
    speed = tr.speed_at(profile, t) * math.pi / 30.0
    # tiltpad's matrix rotor has no angular-acceleration stiffness (ROSS's Ksdt times the
    # acceleration, the disks' Ip coupling of the tilts under a changing speed): off in ROSS too,
    # so that both integrate the same equations.
    y = rotor.run_time_response(speed, force, t, method="newmark", add_to_RHS=rhs,
                                Ksdt=np.zeros((rotor.ndof, rotor.ndof)), **tr.NEWMARK).yout
    return t, y


def test_a_nonlinear_run_up_through_the_first_critical_equals_rosss_newmark(machine):
    """Acceptance 3, on a window of the run-up: from the static equilibrium at 4000 rpm to 4800
    rpm in 0.08 s (10 000 rpm/s), through the synchronous critical (~4400 rpm), unbalance 1e-3 kg
    m at the disk, both bearings nonlinear (Reynolds at every evaluation, pads' tilts as DOFs):
    tiltpad's core against ROSS's Newmark with tiltpad.ross.nonlinear_bearings, the whole
    orbit of both journals and the disk. The full run-up (3000 to 6000 rpm in 0.6 s) is python/benches/ross_runup.py (docs/validation.md)."""
    shaft, disk, exported, loads, b = machine
    me = 1e-3
    profile = [(0.0, 4000.0), (0.08, 4800.0)]
    r = tiltpad.simulate(duration=0.08, rotor=_with_unbalance(exported, me), bearings={n: b for n in BEARING_NODES},
                         model="nonlinear", speed_profile=profile, output_interval=4e-5)
    errors = []
    for dt in (4e-5, 2e-5, 1e-5):
        t, y = _ross_runup(shaft, disk, b, loads, profile, me, dt, 4400.0)
        worst = 0.0
        for n in (*BEARING_NODES, DISK):
            # ROSS's displacements are about the static equilibrium, tiltpad's absolute.
            ours = np.column_stack([r[f"node{n}_x"] - r[f"node{n}_x"][0], r[f"node{n}_y"] - r[f"node{n}_y"][0]])
            theirs = np.column_stack([np.interp(r.time, t, -y[:, 6 * n + 1]), np.interp(r.time, t, y[:, 6 * n])])
            peak = np.abs(ours).max()
            assert peak > 5e-6  # the disk swings 21 um, the journals 10 um
            worst = max(worst, np.abs(theirs - ours).max() / peak)
        errors.append(worst)
    # ROSS's coupling is first order in its step (the film force from the state at the step's
    # start): the largest difference anywhere on the three orbits over the node's peak, observed
    # 1.15 %, 0.58 % and 0.29 % at 4e-5, 2e-5 and 1e-5 s, halving with the step onto tiltpad's
    # result (ratios 2.0). The acceptance: within 1 % at ROSS's converged step (2e-5 s and below:
    # margins of 1.7 and 3.4), and first-order convergence towards tiltpad (ratios within 25 %
    # of 2).
    assert errors[1] < 0.01 and errors[2] < 0.01, errors
    assert all(1.5 < errors[k] / errors[k + 1] < 2.5 for k in range(2)), errors

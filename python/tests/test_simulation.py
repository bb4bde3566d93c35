"""The time domain against `tiltpad simulate` and `tiltpad modes`, and the stepping Simulation:
inputs, outputs, and a saved state that continues bit-identically."""

import csv
import io
import json

import numpy as np
import pytest

import tiltpad
from conftest import EXAMPLES, example


def _csv(text):
    rows = list(csv.reader(io.StringIO(text)))
    return rows[0], np.array([[float(v) for v in r] for r in rows[1:]])


@pytest.mark.parametrize(
    "name, model, extra, kwargs",
    [
        ("five-pad-lbp.json", "nonlinear", ["--unbalance", "1e-4"], dict(unbalance=1e-4)),
        ("five-pad-lbp.json", "kc", ["--force", "x:200:70:30"], dict(forces=[("x", 200, 70, 30)])),
        ("five-pad-jeffcott.json", "synchronous", ["--unbalance", "2e-4", "--speed-profile", "0:6000,0.004:7000"],
         dict(unbalance=2e-4, speed_profile=[(0, 6000), (0.004, 7000)])),
        ("five-pad-lbp-flexible.json", "nonlinear", ["--force", "y:500:100", "--rotor", "rigid", "--mass", "40"],
         dict(forces=[{"axis": "y", "amplitude": 500, "frequency": 100}], mass=40)),
        # The CLI builds the film tables (or reads them from ~/.cache/tiltpad/tables); Python reads
        # the same tables.
        ("five-pad-lbp.json", "tabulated", ["--unbalance", "1e-4"], dict(unbalance=1e-4)),
    ],
)
def test_simulate_equals_the_cli(name, model, extra, kwargs, cli):
    out = cli("simulate", example(name), "--duration", "0.004", "--output-interval", "0.0005", "--model", model, *extra)
    header, want = _csv(out.stdout)
    b = tiltpad.Bearing.from_file(example(name))
    r = tiltpad.simulate(b, 0.004, model=model, output_interval=0.0005, **kwargs)
    assert r.columns == header
    assert r.data.shape == want.shape
    # The CLI prints 7 to 10 significant digits: equal to those.
    scale = np.maximum(np.abs(want).max(axis=0), 1e-300)
    err = np.abs(r.data - want) / scale
    assert err.max() < 1e-6, (header[int(np.argmax(err.max(axis=0)))], err.max())
    assert r.tilt.shape == (len(r), b.pad_count)
    np.testing.assert_array_equal(r.x, r["x"])


def test_modes_equal_the_cli(cli_json):
    for name in ["five-pad-jeffcott.json", "five-pad-lbp.json"]:
        ref = cli_json("modes", example(name), "--format", "json", "--cross-coupling", "1e4")
        got = tiltpad.modes(tiltpad.Bearing.from_file(example(name)), cross_coupling=1e4)
        assert [m["model"] for m in got] == [m["model"] for m in ref]
        for g, w in zip(got, ref):
            assert g["threshold_cross_coupling"] == pytest.approx(w["threshold_cross_coupling"], rel=1e-9)
            assert len(g["modes"]) == len(w["modes"]) and g["overdamped"] == w["overdamped"]
            for gm, wm in zip(g["modes"], w["modes"]):
                assert gm["frequency_hz"] == pytest.approx(wm["frequency_hz"], rel=1e-10)
                assert gm["log_decrement"] == pytest.approx(wm["log_decrement"], rel=1e-8, abs=1e-12)
                assert (gm["station"], gm["whirl"], gm["direction"]) == (wm["station"], wm["whirl"], wm["direction"])


def test_rotor_arguments_equal_the_flags(cli_json):
    ref = cli_json("modes", example("five-pad-lbp.json"), "--format", "json", "--rotor", "rigid", "--mass", "80")
    got = tiltpad.modes(tiltpad.Bearing.from_file(example("five-pad-lbp.json")), rotor={"kind": "rigid", "mass": 80})
    assert got[1]["modes"][0]["log_decrement"] == pytest.approx(ref[1]["modes"][0]["log_decrement"], rel=1e-9)
    with pytest.raises(ValueError) as info:
        tiltpad.modes(tiltpad.Bearing.from_file(example("five-pad-lbp.json")), rotor={"kind": "rigid"})
    assert info.value.field == "rotor.mass"


@pytest.mark.parametrize("model", ["nonlinear", "kc", "synchronous"])
def test_a_restored_state_continues_bit_identically(model):
    b = tiltpad.Bearing.from_file(example("five-pad-jeffcott.json"))
    a = tiltpad.Simulation(b, model=model, unbalance=2e-4)
    a.step(1.3e-3)
    saved = a.state()
    a.step(0.7e-3)
    a.step(1.0e-3)
    end_a = a.outputs()
    # A fresh simulation, restored from the text, takes the same steps to the same bits.
    c = tiltpad.Simulation(b, model=model, unbalance=2e-4)
    c.step(0.2e-3)
    c.set_state(saved)
    assert c.time == 1.3e-3
    c.step(0.7e-3)
    c.step(1.0e-3)
    end_c = c.outputs()
    for k in ("journal", "force", "tilt", "tilt_rate", "disk"):
        assert np.array_equal(end_a[k], end_c[k]), k
    assert end_a["time"] == end_c["time"] and c.state() == a.state()


def test_stepping_with_inputs_and_outputs():
    b = tiltpad.Bearing.from_file(example("five-pad-lbp.json"))
    s = tiltpad.Simulation(b, model="nonlinear")
    o = s.outputs()
    # At the static equilibrium the film carries the load.
    np.testing.assert_allclose(o["force"], -b.load, atol=1e-6 * np.abs(b.load).max())
    np.testing.assert_allclose(o["journal"][:2], s.equilibrium_position)
    # A 20 % load step moves the journal along the load.
    s.set_inputs(external=[0.2 * b.load[0], 0.0])
    for _ in range(20):
        s.step(1e-3)
    o2 = s.outputs()
    assert o2["journal"][0] > o["journal"][0] + 1e-7
    np.testing.assert_allclose(o2["force"][0], -1.2 * b.load[0], rtol=1e-3)
    assert s.force_jacobian().shape == (2, 4)
    with pytest.raises(ValueError) as info:
        s.set_inputs(speed_rpm=-100)
    assert info.value.field == "speed_rpm"
    with pytest.raises(ValueError) as info:
        s.set_inputs(external=[float("nan"), 0.0])
    assert "external" in info.value.field
    # Finite values past the core's limits (one set for the FMU, the ROS 2 node and Python): a
    # journal surface speed above 200 m/s, a specific load above 50 MPa.
    with pytest.raises(ValueError) as info:
        s.set_inputs(speed_rpm=1e300)
    assert "speed" in info.value.field
    with pytest.raises(ValueError) as info:
        s.set_inputs(external=[1e12, 0.0])
    assert "external" in info.value.field
    with pytest.raises(ValueError) as info:
        s.set_state('{"time": "soon"}')
    assert info.value.field == "state"


def test_a_collapsing_film_stops_with_the_rows_reached():
    b = tiltpad.Bearing.from_file(example("five-pad-lbp.json"))
    with pytest.raises(tiltpad.SimulationStopped) as info:
        tiltpad.simulate(b, 0.05, speed_rpm=800, forces=[("x", 4e4, 0.0)], output_interval=1e-3)
    e = info.value
    assert isinstance(e, RuntimeError) and "film" in str(e).lower()
    assert 0 < e.time < 0.05 and len(e.result) >= 2 and e.result.time[-1] <= e.time
    assert e.result.min_film[-1] < e.result.min_film[0]


def test_bad_simulation_arguments_name_the_argument():
    b = tiltpad.Bearing.from_file(example("five-pad-lbp.json"))
    for kwargs, field in [
        (dict(model="linear"), "model"),
        (dict(integrator="euler"), "integrator"),
        (dict(unbalance=-1.0), "unbalance"),
        (dict(rtol=0.5), "rtol"),
        (dict(speed_profile=[(0, 100), (0, 200)]), "speed_profile"),
        (dict(forces=[("z", 1, 2)]), "forces[0].axis"),
        (dict(rotor={"kind": "rigid", "mass": 5, "colour": 1}), "rotor"),
    ]:
        with pytest.raises(ValueError) as info:
            tiltpad.simulate(b, 1e-3, **kwargs)
        assert info.value.field == field, (kwargs, str(info.value))
    with pytest.raises(ValueError) as info:
        tiltpad.simulate(b, -1.0)
    assert info.value.field == "duration"
    d = json.loads((EXAMPLES / "five-pad-lbp.json").read_text())
    del d["rotor"]
    with pytest.raises(ValueError) as info:
        tiltpad.simulate(tiltpad.Bearing(d), 1e-3)
    assert info.value.field == "rotor"


def test_bearing_element_holds_the_equilibrium_force():
    b = tiltpad.Bearing.from_file(example("five-pad-lbp.json"))
    e = tiltpad.Simulation.bearing_element(b)
    x0, y0 = e.equilibrium_position
    f = e.advance_element([x0, y0, 0.0, 0.0], 1e-4)
    np.testing.assert_allclose(f, -b.load, atol=1e-3 * abs(b.load[0]))
    # Pushed towards the loaded pads, the film pushes back harder.
    f2 = e.advance_element([x0 + 2e-6, y0, 0.0, 0.0], 1e-4)
    assert f2[0] < f[0] - 500


def test_a_rotor_of_matrices_made_to_be_the_jeffcott_rotor_simulates_as_it_does():
    """``simulate(rotor={"matrices": ...}, bearings={0: bearing})``: the Jeffcott rotor of
    five-pad-jeffcott.json written as matrices (journal node 0, disk node 1: the symmetric
    half-model, so K is not symmetric) on that bearing, its load a static force at the journal
    node, runs as the Jeffcott rotor does (rounding only: the same equations assembled through
    M⁻¹K)."""
    b = tiltpad.Bearing.from_file(example("five-pad-jeffcott.json"))
    h, k = 1e7, 2e7
    rotor = {
        "matrices": {
            "dofs": ["x", "y"],
            "mass": [[20.0, 0, 0, 0], [0, 20.0, 0, 0], [0, 0, 100.0, 0], [0, 0, 0, 100.0]],
            "stiffness": [[h, 0, -h, 0], [0, h, 0, -h], [-k, 0, k, 0], [0, -k, 0, k]],
        },
        "loads": [{"node": 0, "force": [10670.0, 0.0]}],
        "unbalance": [{"node": 1, "magnitude": 1e-3, "phase_deg": 0.0}],
    }
    m = tiltpad.simulate(duration=0.01, output_interval=1e-3, rotor=rotor, bearings={0: b})
    j = tiltpad.simulate(b, 0.01, output_interval=1e-3, unbalance=1e-3)
    assert "node1_x" in m.columns and "disk_x" not in m.columns
    cp = b.clearance
    # Observed 7.6e-15 Cp in the Rust test of the same rotor (tests/rotor_matrices.rs); 1e-12 Cp.
    assert np.max(np.abs(m["x"] - j["x"])) < 1e-12 * cp
    assert np.max(np.abs(m["node1_x"] - j["disk_x"])) < 1e-12 * cp
    with pytest.raises(tiltpad.InputError) as e:
        tiltpad.simulate(duration=0.01, rotor=rotor, bearings={0: b, 1: "five-pad-jeffcott.json"})
    assert "bearings[1]" in str(e.value)


def test_a_symmetric_rotor_of_matrices_on_two_bearings_moves_as_the_jeffcott_rotor_at_both():
    """``simulate(rotor=..., bearings={0: b, 2: b})``: journal, disk, journal (springs 1e7 N/m
    either side, the two-bearing form of five-pad-jeffcott.json, examples/machine/) under gravity
    sharing 10.67 kN to each bearing: both journals move as the Jeffcott rotor's on one bearing
    (tests/several_bearings.rs in Rust)."""
    b = tiltpad.Bearing.from_file(example("five-pad-jeffcott.json"))
    k = 1e7
    mass = np.diag([20.0, 20.0, 100.0, 100.0, 20.0, 20.0]).tolist()
    stiffness = np.zeros((6, 6))
    for p, q in [(0, 1), (1, 2)]:
        for a in range(2):
            i, j = 2 * p + a, 2 * q + a
            stiffness[i, i] += k
            stiffness[j, j] += k
            stiffness[i, j] -= k
            stiffness[j, i] -= k
    rotor = {
        "matrices": {"dofs": ["x", "y"], "mass": mass, "stiffness": stiffness.tolist()},
        "gravity": [10670.0 / 70.0, 0.0],
        "unbalance": [{"node": 1, "magnitude": 1e-3, "phase_deg": 0.0}],
    }
    m = tiltpad.simulate(duration=0.01, output_interval=1e-3, rotor=rotor, bearings={2: b, 0: b})
    j = tiltpad.simulate(b, 0.01, output_interval=1e-3, unbalance=1e-3)
    for c in ("node0_x", "node2_x", "node1_x", "b0_fx", "b2_fx", "b2_pad5_tilt"):
        assert c in m.columns
    cp = b.clearance
    # The integrator's error in two assemblies: observed 3.4e-8 Cp (positions) and 0.12 N (the
    # film force), 2e-7 Cp and 0.5 N allowed; the two bearings agree to rounding (2.2e-15 Cp,
    # 1e-14 allowed).
    for node in (0, 2):
        for axis in ("x", "y"):
            assert np.max(np.abs(m[f"node{node}_{axis}"] - j[axis])) < 2e-7 * cp
    assert np.max(np.abs(m["b2_fx"] - j["fx"])) < 0.5
    assert np.max(np.abs(m["node0_x"] - m["node2_x"])) < 1e-14 * cp
    # Pad quantities per bearing: the same columns as the one-bearing run's, the two bearings
    # alike; without a node the call says which nodes there are.
    assert m.bearing_nodes == [0, 2] and j.bearing_nodes == []
    for q in ("tilt", "tilt_rate", "pivot"):
        assert m.pads(q, bearing=2).shape == j.pads(q).shape == (len(j), b.pad_count)
    assert np.array_equal(m.pads("tilt", bearing=2)[:, 4], m["b2_pad5_tilt"])
    assert np.array_equal(j.tilt, j.pads("tilt"))
    # Observed 2.5e-8 Cp/Rpiv in Rust (tests/several_bearings.rs), asserted 2e-7 Cp/Rpiv there;
    # Cp/R here (the package has no pivot radius; R < Rpiv, so a little looser).
    assert np.max(np.abs(m.pads("tilt", bearing=0) - j.tilt)) < 2e-7 * cp / b.radius
    with pytest.raises(ValueError, match=r"nodes \[0, 2\]"):
        m.tilt
    with pytest.raises(ValueError, match="bearing=1"):
        m.pads("tilt", bearing=1)

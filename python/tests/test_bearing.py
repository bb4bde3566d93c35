"""Bearing, equilibrium and coefficients against the CLI (`tiltpad coefficients --format json`),
and named errors as ValueError with the field path."""

import json
import threading
import time

import numpy as np
import pytest

import tiltpad
from conftest import EXAMPLES, example

CASES = ["five-pad-lbp.json", "five-pad-lbp-flexible.json", "four-pad-lop.json", "two-axial-groove.json",
         "elliptical.json", "datum-pad.json"]
RATIOS = [0.25, 0.5, 1.0, 2.0]


@pytest.mark.parametrize("name", CASES)
def test_coefficients_equal_the_cli(name, cli_json):
    ref = cli_json("coefficients", example(name), "--frequency-ratios", ",".join(map(str, RATIOS)), "--format", "json")
    b = tiltpad.Bearing.from_file(example(name))
    c = b.coefficients(frequency_ratios=RATIOS)
    assert c.stiffness.shape == (4, 2, 2) and c.damping.shape == (4, 2, 2)
    want_k = np.array([r["stiffness"] for r in ref["coefficients"]])
    want_b = np.array([r["damping"] for r in ref["coefficients"]])
    np.testing.assert_array_equal(c.frequency_ratios, [r["frequency_ratio"] for r in ref["coefficients"]])
    # The same core on the same input: equal to the last bit that JSON's round-trip floats keep.
    np.testing.assert_allclose(c.stiffness, want_k, rtol=1e-13, atol=1e-12 * np.abs(want_k).max())
    np.testing.assert_allclose(c.damping, want_b, rtol=1e-13, atol=1e-12 * np.abs(want_b).max())
    kbar = np.array([r["stiffness_dimensionless"] for r in ref["coefficients"]])
    np.testing.assert_allclose(c.stiffness_dimensionless, kbar, rtol=1e-12, atol=1e-12)
    e, we = c.equilibrium, ref["equilibrium"]
    assert e.x == pytest.approx(we["x"], rel=1e-13) and e.eccentricity_ratio == pytest.approx(we["eccentricity_ratio"], rel=1e-13)
    np.testing.assert_allclose(e.tilt, [p["tilt"] for p in we["pads"]], rtol=1e-12, atol=1e-18)
    np.testing.assert_allclose(e.pad_load, [p["load"] for p in we["pads"]], rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(e.max_pressure, [p["max_pressure"] for p in we["pads"]], rtol=1e-12)
    np.testing.assert_allclose(e.min_film, [p["min_film"] for p in we["pads"]], rtol=1e-12)
    assert list(e.unloaded) == [p["unloaded"] for p in we["pads"]]
    assert e.power_loss == pytest.approx(we["power_loss"], rel=1e-12)
    assert c.sommerfeld == pytest.approx(ref["operating"]["sommerfeld"], rel=1e-14)


def test_speed_and_load_arguments_equal_the_flags(cli_json):
    ref = cli_json("coefficients", example("five-pad-lbp.json"), "--speed-rpm", 9000, "--load", 5000,
                   "--frequency-ratios", "0.7,1", "--format", "json", "--pad-matrices")
    b = tiltpad.Bearing.from_file(example("five-pad-lbp.json"))
    c = b.coefficients([0.7, 1.0], speed_rpm=9000, load=5000)
    np.testing.assert_allclose(c.stiffness, [r["stiffness"] for r in ref["coefficients"]], rtol=1e-12, atol=1e-3)
    np.testing.assert_allclose(c.equilibrium.pad_stiffness, [p["stiffness"] for p in ref["equilibrium"]["pads"]],
                               rtol=1e-12, atol=1e-6)
    # [Wx, Wy] along +X is the same load as the number.
    c2 = b.coefficients([0.7, 1.0], speed_rpm=9000, load=[5000.0, 0.0])
    np.testing.assert_array_equal(c.stiffness, c2.stiffness)


def test_a_dict_is_the_same_bearing_as_its_file():
    d = json.loads((EXAMPLES / "five-pad-lbp.json").read_text())
    a = tiltpad.Bearing(d).coefficients([0.5, 1.0])
    b = tiltpad.Bearing.from_file(example("five-pad-lbp.json")).coefficients([0.5, 1.0])
    np.testing.assert_array_equal(a.stiffness, b.stiffness)
    np.testing.assert_array_equal(a.damping, b.damping)


def test_ratios_are_returned_as_given_and_kc_differs_from_synchronous():
    b = tiltpad.Bearing.from_file(example("five-pad-lbp.json"))
    c = b.coefficients([2.0, 0.5, 1.0])
    np.testing.assert_array_equal(c.frequency_ratios, [2.0, 0.5, 1.0])
    # Wagner & Allaire (2022): stiffer and less damped below synchronous whirl.
    assert c.stiffness[1, 0, 0] > c.stiffness[2, 0, 0] > c.stiffness[0, 0, 0]
    assert c.damping[1, 0, 0] < c.damping[2, 0, 0]
    np.testing.assert_allclose(c.whirl, c.frequency_ratios * 7000 * np.pi / 30)


def _five_pad():
    return json.loads((EXAMPLES / "five-pad-lbp.json").read_text())


@pytest.mark.parametrize(
    "change, field",
    [
        (lambda d: d["pads"].__setitem__("preload", 1.5), "pads.preload"),
        (lambda d: d.__setitem__("pad_clearance", -1e-6), "pad_clearance"),
        (lambda d: d["lubricant"].__setitem__("viscosity", 0.0), "lubricant.viscosity"),
        (lambda d: d.__setitem__("colour", "red"), "colour"),
        (lambda d: d["grid"].__setitem__("axial", 7), "grid.axial"),
        (lambda d: d["operating"].__setitem__("speed_rpm", -7000), "operating.speed_rpm"),
    ],
)
def test_named_errors_are_value_errors_with_the_field_path(change, field):
    d = _five_pad()
    change(d)
    with pytest.raises(ValueError) as info:
        tiltpad.Bearing(d)
    e = info.value
    assert isinstance(e, tiltpad.InputError)
    assert e.field == field and f"`{field}`" in str(e), str(e)
    assert "allowed" in str(e) and e.allowed


def test_error_text_equals_the_clis(cli, tmp_path):
    d = _five_pad()
    d["pads"]["preload"] = 1.5
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(d, indent=2))
    p = cli("coefficients", path, check=False)
    assert p.returncode == 2
    with pytest.raises(tiltpad.InputError) as info:
        tiltpad.Bearing.from_file(path)
    assert str(info.value) in p.stderr, (str(info.value), p.stderr)
    # A JSON syntax error is named by file, line and column, as the CLI names it.
    path.write_text('{"journal_diameter": 0.1,\n  "length" 0.05}')
    p = cli("coefficients", path, check=False)
    with pytest.raises(ValueError) as info:
        tiltpad.Bearing.from_file(path)
    assert f"{path}:2:" in str(info.value) and str(info.value) in p.stderr


def test_argument_errors_name_the_argument():
    b = tiltpad.Bearing.from_file(example("five-pad-lbp.json"))
    for kwargs, field in [
        (dict(speed_rpm=-5), "speed_rpm"),
        (dict(speed_rpm=float("nan")), "speed_rpm"),
        (dict(load="heavy"), "load"),
        (dict(load=[1.0, 2.0, 3.0]), "load"),
        (dict(frequency_ratios=[1.0, -2.0]), "frequency_ratios[1]"),
    ]:
        with pytest.raises(ValueError) as info:
            b.coefficients(**kwargs)
        assert info.value.field == field, (kwargs, str(info.value))
    d = _five_pad()
    del d["operating"]
    with pytest.raises(ValueError, match="speed_rpm"):
        tiltpad.Bearing(d).coefficients([1.0])


def test_a_load_the_film_cannot_carry_is_a_solve_error():
    b = tiltpad.Bearing.from_file(example("five-pad-lbp.json"))
    with pytest.raises(tiltpad.SolveError) as e:
        b.coefficients([1.0], speed_rpm=10, load=5e6)
    # The reason and the value, not the solver's iteration count.
    assert "the load of 5.0000e6 N exceeds what the film can carry at 10 rpm" in str(e.value)
    assert "iterations" not in str(e.value)


def test_the_gil_is_released_while_the_core_computes():
    b = tiltpad.Bearing.from_file(example("five-pad-lbp-thd.json"))  # ~20-80 ms of core time
    ticks = 0
    stop = False

    def count():
        nonlocal ticks
        while not stop:
            ticks += 1
            time.sleep(0)

    t = threading.Thread(target=count)
    t.start()
    before = ticks
    time.sleep(0.02)
    idle_rate = (ticks - before) / 0.02
    t0, before = time.perf_counter(), ticks
    b.coefficients([1.0])
    elapsed = time.perf_counter() - t0
    during = ticks - before
    stop = True
    t.join()
    # With the GIL held for the whole call the counter could not move (at most a few ticks at
    # the call's edges); released, it keeps counting at a good share of its idle rate.
    assert during > max(50, 0.05 * idle_rate * elapsed), (during, idle_rate, elapsed)


def test_with_changes_and_pickle():
    import pickle

    b = tiltpad.Bearing.from_file(example("five-pad-lbp.json"))
    v = b.with_changes(pad_clearance=120e-6, **{"pads.preload": 0.3})
    assert v.clearance == 120e-6 and v.definition["pads"]["preload"] == 0.3
    assert b.definition["pads"]["preload"] == 0.27
    w = pickle.loads(pickle.dumps(v))
    np.testing.assert_array_equal(w.coefficients([1.0]).stiffness, v.coefficients([1.0]).stiffness)
    with pytest.raises(ValueError, match="pads.preload"):
        b.with_changes(**{"pads.preload": 2.0})


def test_a_panic_in_the_core_is_a_runtime_error_and_the_interpreter_lives_on():
    from tiltpad import _native

    for _ in range(3):
        with pytest.raises(RuntimeError, match="internal error in tiltpad.*deliberate test panic"):
            _native._panic_for_test()
    # ... and the module still works.
    assert tiltpad.Bearing.from_file(example("datum-pad.json")).coefficients([1.0]).stiffness.shape == (1, 2, 2)


def test_threads_compute_at_once_and_agree_with_serial_calls():
    from concurrent.futures import ThreadPoolExecutor

    b = tiltpad.Bearing.from_file(example("five-pad-lbp.json"))
    speeds = [5000, 6000, 7000, 8000, 9000, 10000]
    serial = [b.coefficients([0.5, 1.0], speed_rpm=s).stiffness for s in speeds]
    with ThreadPoolExecutor(2) as pool:
        threaded = list(pool.map(lambda s: b.coefficients([0.5, 1.0], speed_rpm=s).stiffness, speeds))
    for a, t in zip(serial, threaded):
        np.testing.assert_array_equal(a, t)

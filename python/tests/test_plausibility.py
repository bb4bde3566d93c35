"""Python is as careful as the CLI: the values newcomers get wrong in units (a viscosity in cP,
an arc in radians, an unbalance in kg) are warned about as tiltpad.PlausibilityWarning where they
enter, the warnings are kept on the result, and they are the CLI's own messages."""

import json
import warnings

import pytest

import tiltpad
from conftest import example


def _definition(**changes):
    with open(example("five-pad-lbp.json"), encoding="utf-8") as f:
        d = json.load(f)
    for path, value in changes.items():
        target = d
        *head, last = path.split("__")
        for key in head:
            target = target[key]
        target[last] = value
    return d


def _caught(make):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = make()
    return result, [str(w.message) for w in caught if issubclass(w.category, tiltpad.PlausibilityWarning)]


def test_a_viscosity_in_centipoise_warns_when_the_bearing_is_made():
    b, messages = _caught(lambda: tiltpad.Bearing(_definition(lubricant__viscosity=30)))
    assert any(m.startswith("lubricant.viscosity = 30") and "cP" in m for m in messages), messages
    assert b.warnings == tuple(messages)
    # The same, as Pa s, is quiet.
    b, messages = _caught(lambda: tiltpad.Bearing(_definition(lubricant__viscosity=0.03)))
    assert messages == [] and b.warnings == ()


def test_an_arc_in_radians_warns():
    _, messages = _caught(lambda: tiltpad.Bearing(_definition(pads__arc_deg=1.0)))
    assert len(messages) == 1 and "radians" in messages[0] and "arc_deg" in messages[0], messages


def test_the_operating_point_warnings_are_issued_and_on_the_result(cli_json, tmp_path):
    d = _definition(lubricant__viscosity=30)
    b, _ = _caught(lambda: tiltpad.Bearing(d))
    c, messages = _caught(lambda: b.coefficients([1.0]))
    # Issued: those of the operating point (the bearing's came when it was made); kept: all,
    # exactly the CLI JSON's "warnings".
    assert any("Sommerfeld" in m for m in messages) and not any("lubricant.viscosity" in m for m in messages)
    path = tmp_path / "cp.json"
    path.write_text(json.dumps(d))
    assert list(c.warnings) == cli_json("coefficients", path, "--format", "json")["warnings"]
    assert c.equilibrium.warnings == c.warnings
    e, _ = _caught(lambda: b.equilibrium())
    assert e.warnings == c.warnings


def test_an_unbalance_in_kilograms_warns_where_it_enters():
    b = tiltpad.Bearing.from_file(example("five-pad-lbp.json"))
    sim, messages = _caught(lambda: tiltpad.Simulation(b, unbalance=0.5))
    assert any(m.startswith("unbalance = 0.5") and "kg m" in m for m in messages), messages
    assert sim.warnings == tuple(messages)
    _, messages = _caught(lambda: b.unbalance_response([3000, 7000], 0.5))
    assert any(m.startswith("unbalance = 0.5") for m in messages), messages
    # In the file's rotor section it is named by its path there.
    kg = tiltpad.Bearing(_definition(rotor__unbalance=0.5))
    _, messages = _caught(lambda: tiltpad.Simulation(kg))
    assert any(m.startswith("rotor.unbalance = 0.5") for m in messages), messages
    # A balanced rotor is quiet, and the run's result carries the (empty) warnings.
    r, messages = _caught(lambda: tiltpad.simulate(b, 2e-4, unbalance=1e-4))
    assert messages == [] and r.warnings == ()


def test_warnings_can_be_made_errors_by_category():
    with warnings.catch_warnings():
        warnings.simplefilter("error", tiltpad.PlausibilityWarning)
        with pytest.raises(tiltpad.PlausibilityWarning):
            tiltpad.Bearing(_definition(lubricant__viscosity=30))

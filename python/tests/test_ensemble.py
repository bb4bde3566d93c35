"""Monte Carlo ensembles: seeded and reproducible; a Dask LocalCluster of two workers and local
processes give exactly the serial result; each sample equals the direct call."""

import numpy as np
import pytest

import tiltpad
from tiltpad import ensemble
from conftest import example

TOLERANCES = {
    "pad_clearance": {"dist": "normal", "std": 3e-6, "low": 104e-6, "high": 120e-6},
    "pads.preload": {"dist": "uniform", "low": 0.22, "high": 0.32},
    "pads.pivot_offset": {"dist": "normal", "std": 0.01},
    "pivot_stiffness": {"dist": "lognormal", "median": 2e9, "sigma": 0.2},
    "speed_rpm": {"dist": "uniform", "low": 6000, "high": 8000},
}
RUN_UP = {"from_rpm": 3000, "to_rpm": 9000, "points": 12, "unbalance": 1e-4}


@pytest.fixture(scope="module")
def bearing():
    return tiltpad.Bearing.from_file(example("five-pad-jeffcott.json"))


@pytest.fixture(scope="module")
def serial(bearing):
    return ensemble.monte_carlo(bearing, TOLERANCES, 24, seed=7, workers=1, whirl_ratio=0.6)


def _same(a, b):
    assert list(a.samples) == list(b.samples) and list(a.outputs) == list(b.outputs)
    for k in a.samples:
        np.testing.assert_array_equal(a.samples[k], b.samples[k])
    for k in a.outputs:
        np.testing.assert_array_equal(a.outputs[k], b.outputs[k])
    assert a.errors == b.errors


def test_seeded_and_reproducible(bearing, serial):
    again = ensemble.monte_carlo(bearing, TOLERANCES, 24, seed=7, workers=1, whirl_ratio=0.6, batch=5)
    _same(serial, again)
    other = ensemble.draw_samples(bearing, TOLERANCES, 24, seed=8)
    assert not np.array_equal(other["pad_clearance"], serial.samples["pad_clearance"])
    assert all(e is None for e in serial.errors), serial.errors
    s = serial.samples
    assert s["pad_clearance"].min() >= 104e-6 and s["pad_clearance"].max() <= 120e-6
    assert 0.22 <= s["pads.preload"].min() and s["pads.preload"].max() <= 0.32


def test_a_sample_equals_the_direct_call(bearing, serial):
    i = 5
    p = {k: float(v[i]) for k, v in serial.samples.items()}
    b = bearing.with_changes(**{k: v for k, v in p.items() if k != "speed_rpm"})
    c = b.coefficients([1.0, 0.6], speed_rpm=p["speed_rpm"])
    assert serial.outputs["kxx"][i] == c.stiffness[0, 0, 0]
    assert serial.outputs["byy_kc"][i] == c.damping[1, 1, 1]
    m = tiltpad.modes(b, speed_rpm=p["speed_rpm"])
    assert serial.outputs["log_dec_kc"][i] == m[1]["modes"][0]["log_decrement"]
    assert serial.outputs["threshold_sync"][i] == m[0]["threshold_cross_coupling"]


def test_local_processes_equal_the_serial_run(bearing, serial):
    par = ensemble.monte_carlo(bearing, TOLERANCES, 24, seed=7, workers=2, whirl_ratio=0.6)
    _same(serial, par)


def test_dask_local_cluster_of_two_workers_equals_the_serial_run(bearing, serial):
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            assert len(client.scheduler_info()["workers"]) == 2
            par = ensemble.monte_carlo(bearing, TOLERANCES, 24, seed=7, client=client, whirl_ratio=0.6)
    _same(serial, par)


def test_run_up_peak_and_failed_samples_and_plots(tmp_path):
    b = tiltpad.Bearing.from_file(example("five-pad-lbp.json"))
    tol = {"pad_clearance": {"dist": "normal", "std_rel": 0.03}, "load": {"dist": "uniform", "low": 5e3, "high": 5e5}}
    r = ensemble.monte_carlo(b, tol, 10, seed=3, workers=1, run_up=RUN_UP)
    ok = np.array([e is None for e in r.errors])
    # Loads past what the film carries fail by name and leave NaN; the others have a peak.
    assert ok.any()
    assert np.isfinite(r.outputs["peak_response"][ok]).all() and (r.outputs["peak_response"][ok] > 0).all()
    assert np.isnan(r.outputs["kxx"][~ok]).all()
    assert all("Error" in e for e in np.array(r.errors, dtype=object)[~ok])
    # The peak equals the linear response it is the maximum of.
    i = int(np.flatnonzero(ok)[0])
    bi = b.with_changes(pad_clearance=float(r.samples["pad_clearance"][i]))
    x = bi.unbalance_response(np.linspace(3000, 9000, 12), 1e-4, load=float(r.samples["load"][i]))
    assert r.outputs["peak_response"][i] == pytest.approx(np.sqrt((np.abs(x) ** 2).sum(axis=1)).max(), rel=1e-12)
    r.plot_histograms(tmp_path / "h.png", names=("kxx", "kyy", "peak_response"))
    r.plot_design_map(tmp_path / "m.png", "pad_clearance", "load", "kxx")
    assert (tmp_path / "h.png").stat().st_size > 1000 and (tmp_path / "m.png").stat().st_size > 1000


def test_bad_tolerances_are_named(bearing):
    with pytest.raises(ValueError) as info:
        ensemble.monte_carlo(bearing, {"pads.preload": {"dist": "beta"}}, 3, seed=1, workers=1)
    assert info.value.field == "tolerances.pads.preload.dist"
    with pytest.raises(ValueError) as info:
        ensemble.monte_carlo(bearing, {"pads.preload": "wide"}, 3, seed=1, workers=1)
    assert info.value.field == "tolerances.pads.preload"


def _run_script(tmp_path, body: str):
    """Run `body` as a script of its own (spawned workers re-import a script, not pytest)."""
    import subprocess
    import sys
    import textwrap

    script = tmp_path / "ensemble_script.py"
    script.write_text(textwrap.dedent(body).format(example=str(example("five-pad-jeffcott.json"))))
    return subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=300,
                          cwd=tmp_path)


UNGUARDED = """
import tiltpad
from tiltpad import ensemble
b = tiltpad.Bearing.from_file({example!r})
ensemble.monte_carlo(b, {{"speed_rpm": {{"dist": "uniform", "low": 6000, "high": 8000}}}}, 4, seed=1, workers=2)
"""


def test_a_script_without_the_main_guard_gets_a_clear_error_not_a_broken_pool(tmp_path):
    r = _run_script(tmp_path, UNGUARDED)
    assert r.returncode != 0
    last = r.stderr.strip().splitlines()[-1]
    assert last.startswith("RuntimeError:") and 'if __name__ == "__main__":' in last and "workers=1" in last, r.stderr
    assert "BrokenProcessPool" not in r.stderr, r.stderr


def test_a_guard_elsewhere_in_the_script_is_caught_in_the_workers(tmp_path):
    # The script has a guard, but the call is outside it: the workers, importing the script,
    # meet the call while they start; the caller gets the reason instead of a bare broken pool.
    r = _run_script(tmp_path, UNGUARDED + '\nif __name__ == "__main__":\n    pass\n')
    assert r.returncode != 0
    last = r.stderr.strip().splitlines()[-1]
    assert last.startswith("RuntimeError: the local worker processes died"), r.stderr
    assert 'if __name__ == "__main__":' in last, r.stderr


def test_the_guarded_script_runs_in_processes(tmp_path):
    r = _run_script(tmp_path, """
import numpy as np
import tiltpad
from tiltpad import ensemble

if __name__ == "__main__":
    b = tiltpad.Bearing.from_file({example!r})
    t = {{"speed_rpm": {{"dist": "uniform", "low": 6000, "high": 8000}}}}
    r = ensemble.monte_carlo(b, t, 4, seed=1, workers=2)
    s = ensemble.monte_carlo(b, t, 4, seed=1, workers=1)
    assert all(np.array_equal(r.outputs[k], s.outputs[k], equal_nan=True) for k in r.outputs)
    print("ok")
""")
    assert r.returncode == 0 and r.stdout.strip() == "ok", r.stderr

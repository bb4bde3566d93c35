"""The package as a newcomer meets it: the documented names reachable from `import tiltpad`."""
import subprocess
import sys


def test_the_submodules_are_reachable_from_import_tiltpad():
    # A fresh interpreter: the other tests import the submodules themselves.
    code = (
        "import tiltpad, sys\n"
        "assert 'tiltpad.ross' not in sys.modules and 'tiltpad.ensemble' not in sys.modules\n"
        "print(callable(tiltpad.ross.bearing_element), callable(tiltpad.ensemble.monte_carlo))\n"
        "assert 'ross' in dir(tiltpad)\n"
        "try:\n"
        "    tiltpad.no_such_name\n"
        "except AttributeError as e:\n"
        "    print('AttributeError', e)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.splitlines()[0] == "True True", out
    assert "no_such_name" in out.splitlines()[1], out


def test_a_diameter_in_millimetres_warns_as_the_cli_does():
    import json
    import warnings
    from pathlib import Path

    import tiltpad

    definition = json.loads((Path(__file__).resolve().parents[2] / "examples" / "five-pad-lbp.json").read_text())
    definition["journal_diameter"] = 101.6  # millimetres typed where the file takes metres
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        tiltpad.Bearing(definition)
    messages = [str(w.message) for w in caught if issubclass(w.category, tiltpad.PlausibilityWarning)]
    assert any("journal_diameter" in m and "metres" in m for m in messages), messages
    # The shipped example itself is plausible: no warning.
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        tiltpad.Bearing(json.loads((Path(__file__).resolve().parents[2] / "examples" / "five-pad-lbp.json").read_text()))
    assert not [w for w in caught if issubclass(w.category, tiltpad.PlausibilityWarning)]


def test_the_extras_are_installed_as_a_user_installs_them_and_ross_imports():
    # python/ci.sh installs "./python[ross,ensemble]" as the README says: every requirement of
    # those extras (from the installed package's own metadata, so pyproject.toml is what is
    # checked) is met, and ROSS and tiltpad.ross import from it in a fresh interpreter (plotly 7
    # broke `import ross` while the extra did not pin it).
    from importlib.metadata import PackageNotFoundError, requires, version

    from packaging.requirements import Requirement

    extras = [Requirement(r) for r in requires("tiltpad") or [] if "extra ==" in r]
    wanted = {e: [r for r in extras if r.marker.evaluate({"extra": e})] for e in ("ross", "ensemble")}
    assert all(wanted.values()), wanted
    for extra, reqs in wanted.items():
        for r in reqs:
            try:
                installed = version(r.name)
            except PackageNotFoundError:
                raise AssertionError(f"the [{extra}] extra's {r} is not installed") from None
            assert r.specifier.contains(installed, prereleases=True), f"[{extra}]: {r.name} {installed} is not {r}"
    code = "import ross, tiltpad.ross, tiltpad.ensemble, dask.distributed, matplotlib; print(ross.__version__)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().splitlines()[-1] == version("ross-rotordynamics"), out.stdout

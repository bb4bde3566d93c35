"""The cost of one sample of the ensemble snippet in python/README.md, without and with its run-up.

    python python/benches/ensemble_cost.py [--samples 20] [--run-up-samples 10]

The README's tolerances on the five-pad Jeffcott example, KC at whirl ratio 0.6, in this process
(workers=1: no process start-up in the figure). Each sample is timed on its own (monte_carlo with
one sample per seed), because a run-up's cost depends on the drawn bearing: the script prints
the median and the range per sample, without and with the run-up (30 speeds from 2000 to 9000
rpm, unbalance 1e-4 kg m, rigid 60 kg rotor), and what 1000 samples take serially at the median.
"""

import argparse
import statistics
import time
from pathlib import Path

import tiltpad
from tiltpad import ensemble

REPO = Path(__file__).resolve().parents[2]
TOLERANCES = {
    "pad_clearance": {"dist": "normal", "std": 3e-6, "low": 104e-6, "high": 120e-6},
    "pads.preload": {"dist": "uniform", "low": 0.22, "high": 0.32},
    "pads.pivot_offset": {"dist": "normal", "std": 0.01},
    "pivot_stiffness": {"dist": "lognormal", "median": 2e9, "sigma": 0.2},
    "speed_rpm": {"dist": "uniform", "low": 6000, "high": 8000},
}
RUN_UP = {"from_rpm": 2000, "to_rpm": 9000, "points": 30, "unbalance": 1e-4, "rotor": {"kind": "rigid", "mass": 60}}


def per_sample(bearing, n, run_up):
    times = []
    for seed in range(n):
        t = time.perf_counter()
        r = ensemble.monte_carlo(bearing, TOLERANCES, 1, seed=seed, workers=1, whirl_ratio=0.6, run_up=run_up)
        times.append(time.perf_counter() - t)
        assert r.errors == [None], r.errors
    return times


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=20)
    ap.add_argument("--run-up-samples", type=int, default=10)
    a = ap.parse_args()
    b = tiltpad.Bearing.from_file(REPO / "examples" / "five-pad-jeffcott.json")
    per_sample(b, 1, None)  # warm-up: the first call loads the module's tables
    for label, n, run_up in (("without run_up", a.samples, None), ("with run_up", a.run_up_samples, RUN_UP)):
        t = per_sample(b, n, run_up)
        med = statistics.median(t)
        print(f"{label}: median {med * 1e3:.0f} ms per sample, {min(t) * 1e3:.0f}-{max(t) * 1e3:.0f} ms over {n} "
              f"samples; 1000 samples about {med * 1000:.0f} s serially")


if __name__ == "__main__":
    main()

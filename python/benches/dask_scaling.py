"""Scaling of an ensemble on Dask: the same seeded 1000 operating points on a LocalCluster of
1 and of 2 workers (one thread each), and serially in this process for reference.

    python python/benches/dask_scaling.py [--samples 1000] [--workers 1,2]

Each sample: the five-pad Jeffcott example at a speed and load drawn uniformly (5000-9000 rpm,
5-15 kN) with the pad clearance and preload drawn from their tolerances: equilibrium,
synchronous and KC coefficients, and the modes and thresholds of both bearing models. Prints the
wall time, samples per second and the speed-up, and checks that every run equals the serial one.
"""

import argparse
import time
from pathlib import Path

import numpy as np

import tiltpad
from tiltpad import ensemble

REPO = Path(__file__).resolve().parents[2]
TOL = {
    "pad_clearance": {"dist": "normal", "std": 3e-6, "low": 104e-6, "high": 120e-6},
    "pads.preload": {"dist": "uniform", "low": 0.22, "high": 0.32},
    "speed_rpm": {"dist": "uniform", "low": 5000, "high": 9000},
    "load": {"dist": "uniform", "low": 5e3, "high": 15e3},
}


def main():
    from dask.distributed import Client, LocalCluster

    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=1000)
    ap.add_argument("--workers", default="1,2")
    a = ap.parse_args()
    b = tiltpad.Bearing.from_file(REPO / "examples" / "five-pad-jeffcott.json")
    t0 = time.perf_counter()
    ref = ensemble.monte_carlo(b, TOL, a.samples, seed=2026, workers=1, whirl_ratio=0.6)
    t_serial = time.perf_counter() - t0
    print(f"serial (this process): {t_serial:.1f} s, {a.samples / t_serial:.1f} samples/s, "
          f"{sum(e is not None for e in ref.errors)} failed samples")
    base = None
    for n in [int(w) for w in a.workers.split(",")]:
        with LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
                Client(cluster) as client:
            client.run(lambda: __import__("tiltpad"))  # import on the workers before the clock starts
            t0 = time.perf_counter()
            r = ensemble.monte_carlo(b, TOL, a.samples, seed=2026, client=client, whirl_ratio=0.6)
            dt = time.perf_counter() - t0
        same = all(np.array_equal(r.outputs[k], ref.outputs[k], equal_nan=True) for k in ref.outputs)
        base = base or dt
        print(f"LocalCluster {n} worker(s): {dt:.1f} s, {a.samples / dt:.1f} samples/s, speed-up {base / dt:.2f} "
              f"(vs 1 worker), identical to serial: {same}")


if __name__ == "__main__":
    main()

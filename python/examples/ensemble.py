"""Monte Carlo over manufacturing tolerances and operating speed, with histograms and a design
map; serial, in local processes, or on a Dask cluster.

    python python/examples/ensemble.py [--samples 200] [--scheduler tcp://host:8786] [--out mc]

Writes mc-histograms.png and mc-map.png.
"""

import argparse
from pathlib import Path

import numpy as np

import tiltpad
from tiltpad import ensemble

REPO = Path(__file__).resolve().parents[2]


# The guard is needed: local worker processes start a fresh interpreter that imports this file.
def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=200)
    ap.add_argument("--scheduler", help="a Dask scheduler address (default: local processes)")
    ap.add_argument("--out", default="mc")
    a = ap.parse_args()

    b = tiltpad.Bearing.from_file(REPO / "examples" / "five-pad-jeffcott.json")
    tolerances = {
        "pad_clearance": {"dist": "normal", "std": 3e-6, "low": 104e-6, "high": 120e-6},
        "pads.preload": {"dist": "uniform", "low": 0.22, "high": 0.32},
        "pads.pivot_offset": {"dist": "normal", "std": 0.01, "low": 0.47, "high": 0.53},
        "pivot_stiffness": {"dist": "lognormal", "median": 2e9, "sigma": 0.25},
        "speed_rpm": {"dist": "uniform", "low": 6000, "high": 8000},
    }
    client = None
    if a.scheduler:
        from dask.distributed import Client

        client = Client(a.scheduler)
    r = ensemble.monte_carlo(b, tolerances, a.samples, seed=1, client=client, whirl_ratio=0.6,
                             run_up={"from_rpm": 2000, "to_rpm": 9000, "points": 30, "unbalance": 1e-4,
                                     "rotor": {"kind": "rigid", "mass": 60.0}})
    ok = np.array([e is None for e in r.errors])
    print(f"{ok.sum()} of {len(r)} samples solved")
    for k in ("kxx", "kxx_kc", "log_dec_sync", "log_dec_kc", "threshold_kc", "peak_response"):
        v = r.outputs[k][ok]
        print(f"{k:>14}: mean {v.mean():.4g}, 5 % {np.percentile(v, 5):.4g}, 95 % {np.percentile(v, 95):.4g}")
    r.plot_histograms(f"{a.out}-histograms.png")
    r.plot_design_map(f"{a.out}-map.png", "pad_clearance", "pads.preload", "log_dec_kc")
    print(f"wrote {a.out}-histograms.png, {a.out}-map.png")


if __name__ == "__main__":
    main()

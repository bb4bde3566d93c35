"""What a Python call adds to the core for one operating point.

    python python/benches/overhead.py [CONFIG] [--repeats N]

The core's time is measured inside Rust (`_native.NativeBearing.time_core`: the same
equilibrium + KC reduction, no Python in the loop); the Python time is `Bearing.coefficients`
(argument conversion, GIL release, the result's dicts and numpy arrays). Medians of N calls,
interleaved so that the machine's drift hits both alike. Target (issue 15): at most +10 %.
"""

import argparse
import statistics
import time
from pathlib import Path

import tiltpad

REPO = Path(__file__).resolve().parents[2]

ap = argparse.ArgumentParser()
ap.add_argument("config", nargs="?", default=str(REPO / "examples" / "five-pad-lbp.json"))
ap.add_argument("--repeats", type=int, default=40)
a = ap.parse_args()
b = tiltpad.Bearing.from_file(a.config)
ratios = [0.1 * k for k in range(1, 31)]  # 30 whirl ratios, as `cargo bench --bench core`
core, py = [], []
b.coefficients(ratios)
for _ in range(a.repeats):
    core.append(b._native.time_core(ratios, 1))
    t = time.perf_counter()
    b.coefficients(ratios)
    py.append(time.perf_counter() - t)
c, p = statistics.median(core), statistics.median(py)
print(f"{Path(a.config).name}: core {c * 1e3:.3f} ms, Python call {p * 1e3:.3f} ms, "
      f"overhead {(p / c - 1) * 100:+.1f} % ({(p - c) * 1e6:.0f} us) over {a.repeats} interleaved calls")

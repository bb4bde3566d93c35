"""Read a tiltpad recording back with rerun-sdk (the crate's version) and check it against the CSV
of the same run. Run by tests/rerun_recording.rs.

Checks: the entities and their row counts; the journal positions, logged about the static
equilibrium that `/static_values` states, equal the CSV's; every pressure map carries a colour
range (the one `/static_values` states, or a raised one), so that the viewer does not draw it in
one colour; the pads' tilt series have one colour each and every series one fixed width; the
orbit view has axes; the event log tells what happens (a handful of events, not one per speed
step); the envelopes and the 1x (Bode) series exist, and the last revolution's 1x amplitude and
phase of journal x are the CSV's (the same tracking filter applied to its x and shaft angle).

usage: rerun_read.py RECORDING.rrd RUN.csv EVERY PADS RUN_NAME
       rerun_read.py RECORDING.rrd - ROWS PADS RUN_NAME   (no CSV: every series has ROWS rows)
"""
import csv
import json
import math
import sys

from rerun.experimental import RrdReader

rrd, csv_path, every, pads, run = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]


def fail(msg):
    print(f"FAIL: {msg}", flush=True)
    sys.exit(1)


reader = RrdReader(rrd)
if not reader.blueprints:
    fail("no blueprint in the recording")
chunks = reader.stream().to_chunks()
rows = {}
data = {}
statics = {}
styles = {}  # series entity -> (colour, width)
ranges = []  # the pressure maps' colour ranges
strips = {}  # static line strips of the plots against speed: entity -> the last one logged
for c in chunks:
    path = str(c.entity_path)
    # Rows on the simulated-time timeline (static rows, such as a series' style, have none).
    if "sim_time" in c.timeline_names:
        rows[path] = rows.get(path, 0) + c.num_rows
    else:
        rows.setdefault(path, 0)
    batch = c.to_record_batch()
    if path == "/static_values":
        statics = {n: batch.column(n).to_pylist()[0] for n in batch.schema.names if not n.startswith("rerun.")}
        statics = {n: v if n == "tilts_rad" else v[0] for n, v in statics.items()}
    if "SeriesLines:colors" in batch.schema.names:
        colours = batch.column("SeriesLines:colors").to_pylist()[0]
        widths = batch.column("SeriesLines:widths").to_pylist()[0] if "SeriesLines:widths" in batch.schema.names else None
        styles[path] = (colours[0] if colours else None, widths[0] if widths else None)
    if path.startswith("/plots/") and "LineStrips2D:strips" in batch.schema.names:
        logged = [v for v in batch.column("LineStrips2D:strips").to_pylist() if v]
        if logged:
            strips[path] = logged[-1][0]
    if path.startswith("/pressure/"):
        if "Tensor:value_range" not in batch.schema.names:
            fail(f"{path}: a pressure map without a colour range")
        ranges.extend(tuple(v[0]) for v in batch.column("Tensor:value_range").to_pylist() if v)
    if "sim_time" in batch.schema.names:
        times = batch.column("sim_time").cast("int64").to_pylist()
        for name in batch.schema.names:
            if name.endswith(":scalars"):
                values = batch.column(name).to_pylist()
                data.setdefault(path, []).extend((t * 1e-9, v[0]) for t, v in zip(times, values) if v)

if csv_path == "-":
    # No CSV of the run: the series must each have `every` rows (the states streamed).
    table = None
    n_csv, every = every, 1
else:
    with open(csv_path) as f:
        table = list(csv.DictReader(f))
    n_csv = len(table)
expected = math.ceil(n_csv / every)
expected_pressure = len(range(0, n_csv, every * 10))
need = [f"/timeseries/{q}/{run}" for q in ("journal_x", "journal_y", "speed", "force_x", "force_y", "min_film", "max_pressure")]
need += [f"/timeseries/tilt/{run}/pad_{k}" for k in range(1, pads + 1)]
need += [f"/bearing/{run}/pads", f"/bearing/{run}/journal", f"/bearing/{run}/orbit", f"/orbit_journal/{run}/path"]
for path in need:
    if rows.get(path) != expected:
        fail(f"{path}: {rows.get(path)} rows, expected {expected} ({n_csv} CSV rows, every {every})")
for k in range(1, pads + 1):
    path = f"/pressure/{run}/pad_{k}"
    if rows.get(path) != expected_pressure:
        fail(f"{path}: {rows.get(path)} rows, expected {expected_pressure}")
if "/bearing/equilibrium" not in rows or (table is not None and not rows.get("/events")):
    fail(f"missing the equilibrium or the events: {sorted(rows)}")
for key in ("journal_x_m", "journal_y_m", "force_x_n", "force_y_n", "min_film_m", "pressure_range_pa", "tilts_rad"):
    if key not in statics:
        fail(f"/static_values lacks {key}: {statics}")
if len(statics["tilts_rad"]) != pads:
    fail(f"/static_values: {len(statics['tilts_rad'])} static tilts for {pads} pads")
if "disk_x_m" in statics:
    # A Jeffcott rotor: the disk's series and orbit too.
    for path in (f"/timeseries/disk_x/{run}", f"/timeseries/disk_y/{run}", f"/orbit_disk/{run}/path"):
        if rows.get(path) != expected:
            fail(f"{path}: {rows.get(path)} rows, expected {expected}")
if "/orbit_journal/axes/labels" not in rows or "/summary" not in rows:
    fail(f"no orbit axes or no summary: {sorted(rows)}")
# The pressure maps' colour range: from 0 to the stated top, never below it.
stated = statics["pressure_range_pa"] * 1e-6
if not ranges or any(lo != 0.0 or hi < stated * (1 - 1e-6) for lo, hi in ranges):
    fail(f"pressure colour ranges {sorted(set(ranges))[:5]}, stated 0-{stated} MPa")
tilt_colours = [styles.get(f"/timeseries/tilt/{run}/pad_{k}", (None, None))[0] for k in range(1, pads + 1)]
if None in tilt_colours or len(set(tilt_colours)) != pads:
    fail(f"the pads' tilt series are not one colour each: {tilt_colours}")
widths = {w for p, (_, w) in styles.items() if p.startswith("/timeseries/")}
if len(widths) != 1 or None in widths:
    fail(f"series widths {widths}: one fixed width expected")
# Events only when something happens: the start, a speed change's start, end and 1000 rpm marks,
# film warnings, a stop, a raised pressure range.
if (rows.get("/events") or 0) > 12:
    fail(f"{rows.get('/events')} events: the log is flooded")

if table is None:
    print(json.dumps({"entities": len(rows), "rows_per_series": expected, "pressure_rows": expected_pressure,
                      "events": rows.get("/events")}))
    sys.exit(0)

# The logged journal positions are the CSV's (which has 10 significant digits).
by_time = {round(float(r["time"]), 9): r for r in table}
worst = 0.0
for axis in ("x", "y"):
    series = sorted(data[f"/timeseries/journal_{axis}/{run}"])
    if len(series) != expected:
        fail(f"journal {axis}: {len(series)} values")
    for t, v in series:
        row = by_time.get(round(t, 9))
        if row is None:
            fail(f"no CSV row at t = {t}")
        ref = float(row[axis])
        # Logged about the static equilibrium, in µm.
        err = abs(v * 1e-6 + statics[f"journal_{axis}_m"] - ref)
        worst = max(worst, err)
        # The CSV has 10 significant digits: half a unit of the last one.
        if err > 5.0000001e-10 * abs(ref) + 1e-300:
            fail(f"journal {axis} at t = {t}: recording {v!r} µm about {statics[f'journal_{axis}_m']!r} m, CSV {ref!r} m")
# The 1x tracking filter: each revolution's 1x amplitude and phase of x, x = A cos(phi + p).
one_x = None
if "angle" in table[0]:
    # A run of tiltpad simulate (its CSV has the shaft angle), longer than a revolution.
    amp, phase = sorted(data.get(f"/bode/amplitude/journal/{run}", [])), sorted(data.get(f"/bode/phase/journal/{run}", []))
    if not amp or len(amp) != len(phase) or f"/envelope/journal_x/{run}" not in rows:
        fail(f"no 1x series or no envelope: {len(amp)} amplitudes, {len(phase)} phases")
    t_prev = amp[-2][0] if len(amp) > 1 else -1.0
    window = [r for r in table if t_prev + 1e-6 < float(r["time"]) <= amp[-1][0] + 1e-6]
    xs = [float(r["x"]) for r in window]
    mean = sum(xs) / len(xs)
    re_ = sum((x - mean) * math.cos(float(r["angle"])) for x, r in zip(xs, window))
    im_ = -sum((x - mean) * math.sin(float(r["angle"])) for x, r in zip(xs, window))
    a_csv, p_csv = 2 * math.hypot(re_, im_) / len(xs) * 1e6, math.degrees(math.atan2(im_, re_))
    if abs(amp[-1][1] - a_csv) > 1e-4 * a_csv or abs(phase[-1][1] - p_csv) > 1e-2:
        fail(f"1x of journal x: recording {amp[-1][1]} um, {phase[-1][1]} deg; CSV {a_csv} um, {p_csv} deg")
    one_x = [round(a_csv, 4), round(p_csv, 2)]
    # The plots against speed and the polar plot (redrawn at the end with every revolution):
    # one point per revolution, the polar plot's radii in proportion to the amplitudes and its
    # angles the phase series' (the phasor A e^{-i lag}, lag = -p), up to float32 screen
    # coordinates.
    for name in ("bode_amplitude", "bode_phase", "polar"):
        got = strips.get(f"/plots/{name}/series_0")
        if got is None or len(got) != len(amp):
            fail(f"/plots/{name}: {None if got is None else len(got)} points for {len(amp)} revolutions")
    # The polar frame is 60 x 60 screen units, symmetric about the origin (its centre, at (30,
    # -30)), data y up along screen -y (Rerun's 2-D views have y down).
    polar = [(q[0] - 30.0, -(q[1] + 30.0)) for q in strips["/plots/polar/series_0"]]
    radii = [math.hypot(*q) for q in polar]
    big = [k for k in range(len(amp)) if amp[k][1] > 0.05 * max(a for _, a in amp)]
    scale = [radii[k] / amp[k][1] for k in big]
    if max(scale) - min(scale) > 1e-4 * max(scale):
        fail(f"polar radii not proportional to the 1x amplitudes: scale {min(scale)}..{max(scale)}")
    for k in big:
        d = math.degrees(math.atan2(polar[k][1], polar[k][0])) - phase[k][1]
        if abs((d + 180) % 360 - 180) > 0.05:
            fail(f"polar angle at revolution {k}: {math.degrees(math.atan2(polar[k][1], polar[k][0]))} deg, phase {phase[k][1]} deg")
print(json.dumps({"entities": len(rows), "rows_per_series": expected, "pressure_rows": expected_pressure,
                  "events": rows.get("/events"), "pressure_range_mpa": stated, "largest_difference_m": worst,
                  "one_x_um_deg": one_x}))

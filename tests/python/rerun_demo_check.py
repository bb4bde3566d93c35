"""Check the demonstration's recordings as a person looking at them would. Run by
tests/rerun_recording.rs.

usage: rerun_demo_check.py RECORDING.rrd [RECORDING.rrd ...]

For each recording:
- a blueprint is present;
- every model's latest orbit (disk and journal) spans both axes: its smaller extent is at least a
  tenth of its larger one (an orbit that is a line says nothing about the models);
- the summary text is present, with the case and the percentage differences;
- every logged series varies (no flat lines), and no series is logged for a quantity a model does
  not compute: no pad tilts or film for the synchronous model (its pads are not states), no
  pressures but for the nonlinear model;
- the static plots (the journal's spectrum, Campbell diagram, log decrement against
  cross-coupling, kxx and bxx against the whirl frequency) are present; KC is drawn over the
  nonlinear model; every pad's tilt shows;
- every raw series has its envelope (`/envelope/...`: two values a row, the largest not below the
  smallest, fewer rows than the raw series) and every view a frame (`.../0_scale`);
- the threshold recording has the measured log decrement beside the whirl panel.
Prints one JSON line per recording.
"""
import json
import sys

from rerun.experimental import RrdReader

MODELS = ("nonlinear", "KC", "synchronous")
# The series' entity names: ranked so that the views draw KC on top (see comparison.rs, Run::path).
PATHS = {"nonlinear": "1_nonlinear", "synchronous": "2_synchronous", "KC": "3_KC"}


def fail(msg):
    print(f"FAIL: {msg}", flush=True)
    sys.exit(1)


for rrd in sys.argv[1:]:
    reader = RrdReader(rrd)
    if not reader.blueprints:
        fail(f"{rrd}: no blueprint")
    last_strip = {}  # entity -> (time, points) of its latest row
    scalars = {}  # entity -> values
    texts = {}
    pairs = {}  # envelope entity -> its rows ([largest, smallest])
    paths = set()
    orders = {}  # entity -> its lines' draw order
    for c in reader.stream().to_chunks():
        path = str(c.entity_path)
        paths.add(path)
        batch = c.to_record_batch()
        names = batch.schema.names
        times = batch.column("sim_time").cast("int64").to_pylist() if "sim_time" in names else None
        if "LineStrips2D:strips" in names and times is not None:
            for t, strips in zip(times, batch.column("LineStrips2D:strips").to_pylist()):
                if strips and (path not in last_strip or t >= last_strip[path][0]):
                    last_strip[path] = (t, strips[0])
        for name in names:
            if name.endswith(":scalars") and times is not None:
                rows = [v for v in batch.column(name).to_pylist() if v]
                scalars.setdefault(path, []).extend(v[0] for v in rows)
                if path.startswith("/envelope/"):
                    pairs.setdefault(path, []).extend(rows)
        if "LineStrips2D:draw_order" in names:
            orders[path] = next((v[0] for v in batch.column("LineStrips2D:draw_order").to_pylist() if v), None)
        if "TextDocument:text" in names:
            texts[path] = " ".join(t[0] for t in batch.column("TextDocument:text").to_pylist() if t)

    orbits = {}
    for station in ("orbit_disk", "orbit_journal"):
        for model in MODELS:
            entity = f"/{station}/{model}/path"
            if entity not in last_strip:
                fail(f"{rrd}: no orbit {entity}")
            pts = last_strip[entity][1]
            ext = [max(p[i] for p in pts) - min(p[i] for p in pts) for i in (0, 1)]
            ratio = min(ext) / max(ext) if max(ext) > 0 else 0.0
            orbits[f"{station}/{model}"] = round(ratio, 3)
            if ratio < 0.1:
                fail(f"{rrd}: {entity} spans {ext} (smaller / larger = {ratio:.3f} < 0.1): a line, not an orbit")

    summary = texts.get("/summary", "")
    if "What synchronous coefficients miss" not in summary or "%" not in summary or "Case" not in summary:
        fail(f"{rrd}: summary text missing or incomplete: {summary[:200]!r}")

    forbidden = [p for p in scalars if p.startswith("/series/tilt_synchronous/") or p == "/series/min_film/2_synchronous"]
    forbidden += [p for p in scalars if p.startswith("/series/max_pressure/") and not p.endswith(("/1_nonlinear", "/0_scale"))]
    if forbidden:
        fail(f"{rrd}: series of quantities the model does not compute: {forbidden}")
    flat = []
    for p, v in scalars.items():
        # A view's frame (an invisible series at its ends, see comparison.rs, frame) is two rows.
        if not p.startswith(("/series/", "/envelope/")) or p.endswith("/0_scale"):
            continue
        scale = max(abs(x) for x in v)
        if len(v) < 10 or max(v) - min(v) <= 1e-6 * max(scale, 1e-30):
            flat.append((p, len(v), min(v), max(v)))
    if flat:
        fail(f"{rrd}: flat series: {flat}")
    needed = [f"/series/{q}/{PATHS[m]}" for q in ("disk_x", "disk_y", "journal_x", "amplitude") for m in MODELS]
    for m in ("nonlinear", "KC"):
        pads = sorted(p.rsplit("_", 1)[-1] for p in scalars
                      if p.startswith(f"/series/tilt_{m}/") and not p.endswith("/0_scale"))
        if pads != ["1", "2", "3", "4", "5"]:
            fail(f"{rrd}: tilt series of {m} for pads {pads}, not all five")
    needed += ["/series/max_pressure/1_nonlinear"]
    missing = [p for p in needed if p not in scalars]
    if missing:
        fail(f"{rrd}: missing series {missing}")
    for plot in ("/plots/campbell/series_0", "/plots/log_decrement/series_0", "/plots/campbell/axes/labels",
                 "/plots/campbell/axes/grid", "/plots/kxx/series_0", "/plots/bxx/series_1"):
        if plot not in paths:
            fail(f"{rrd}: missing {plot}")
    # KC drawn over the nonlinear model (it agrees with it: a line inside its halo), in every view.
    for station in ("orbit_disk", "orbit_journal", "bearing"):
        part = "trail" if station == "bearing" else "path"
        kc, nl = orders.get(f"/{station}/KC/{part}"), orders.get(f"/{station}/nonlinear/{part}")
        if kc is None or nl is None or not kc > nl:
            fail(f"{rrd}: {station}: KC's draw order {kc} not above the nonlinear model's {nl}")
    for p, v in scalars.items():
        if not p.startswith("/series/") or p.endswith("/0_scale") or p.startswith("/series/amplitude/"):
            continue
        e = "/envelope/" + p[len("/series/"):]
        rows = pairs.get(e, [])
        if not rows or not all(len(r) == 2 and r[0] >= r[1] for r in rows) or len(rows) >= len(v):
            fail(f"{rrd}: {p}: no envelope {e} of [largest, smallest] rows fewer than the raw series' ({len(rows)})")
        view = p.rsplit("/", 1)[0]
        if view + "/0_scale" not in scalars or view.replace("/series/", "/envelope/") + "/0_scale" not in scalars:
            fail(f"{rrd}: {view}: no frame series")
    if "/plots/spectrum/series_0" not in paths:
        fail(f"{rrd}: no spectrum plot")
    if "threshold" in rrd and "measured" not in texts.get("/whirl_note", ""):
        fail(f"{rrd}: no measured log decrement beside the whirl panel")
    if "threshold" in rrd and "/plots/log_decrement/series_2" not in paths:
        fail(f"{rrd}: the log-decrement plot does not mark the recording's Q")
    print(json.dumps({"recording": rrd.rsplit("/", 1)[-1], "series": len(scalars), "orbit_minor_over_major": orbits}))

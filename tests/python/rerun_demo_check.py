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
- the static plots (Campbell diagram, log decrement against cross-coupling) are present.
Prints one JSON line per recording.
"""
import json
import sys

from rerun.experimental import RrdReader

MODELS = ("nonlinear", "KC", "synchronous")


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
    paths = set()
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
                scalars.setdefault(path, []).extend(v[0] for v in batch.column(name).to_pylist() if v)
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

    forbidden = [p for p in scalars if p.startswith("/series/tilt_synchronous/") or p == "/series/min_film/synchronous"]
    forbidden += [p for p in scalars if p.startswith("/series/max_pressure/") and not p.endswith("/nonlinear")]
    if forbidden:
        fail(f"{rrd}: series of quantities the model does not compute: {forbidden}")
    flat = []
    for p, v in scalars.items():
        if not p.startswith("/series/"):
            continue
        scale = max(abs(x) for x in v)
        if len(v) < 10 or max(v) - min(v) <= 1e-6 * max(scale, 1e-30):
            flat.append((p, len(v), min(v), max(v)))
    if flat:
        fail(f"{rrd}: flat series: {flat}")
    needed = [f"/series/{q}/{m}" for q in ("disk_x", "disk_y", "journal_x", "amplitude") for m in MODELS]
    needed += [f"/series/tilt_{m}/pad_1" for m in ("nonlinear", "KC")] + ["/series/max_pressure/nonlinear"]
    missing = [p for p in needed if p not in scalars]
    if missing:
        fail(f"{rrd}: missing series {missing}")
    for plot in ("/plots/campbell/series_0", "/plots/log_decrement/series_0", "/plots/campbell/axes/labels"):
        if plot not in paths:
            fail(f"{rrd}: missing {plot}")
    print(json.dumps({"recording": rrd.rsplit("/", 1)[-1], "series": len(scalars), "orbit_minor_over_major": orbits}))

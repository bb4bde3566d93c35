"""Bearings, their coefficients, modes and time-domain simulation: numpy over ``tiltpad._native``.

This module converts and documents; every number comes from the Rust core. Keyword arguments
mirror the CLI's flags (``--speed-rpm`` is ``speed_rpm=``, ``--frequency-ratios`` is
``frequency_ratios=``), and the results carry the fields of the CLI's JSON and CSV outputs.
"""

from __future__ import annotations

import json
import math
import os
import warnings
from dataclasses import dataclass, field
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from . import _native

#: The CLI's default whirl ratios (``--frequency-ratios 0.25,0.5,1,2``).
DEFAULT_RATIOS = (0.25, 0.5, 1.0, 2.0)


def _err(field_path: str, value: Any, allowed: str) -> "_native.InputError":
    """An InputError as the core words it, with ``.field``, ``.value`` and ``.allowed``."""
    e = _native.InputError(f"invalid `{field_path}` = {value}: allowed {allowed}")
    e.field, e.value, e.allowed = field_path, str(value), allowed
    return e


def _rotor_json(rotor: Mapping[str, Any] | None) -> str | None:
    if rotor is None:
        return None
    if not isinstance(rotor, Mapping):
        raise _err("rotor", repr(rotor), "a dict like the bearing file's \"rotor\" section")
    return json.dumps(dict(rotor))


class PlausibilityWarning(UserWarning):
    """A value the model accepts but that no bearing of this kind has (millimetres taken for
    metres, a viscosity in cP, an arc in radians, an unbalance in kg instead of kg m, a
    Sommerfeld number no bearing runs at, ...): the CLI's plausibility warnings, with their
    limits and sources in the core (``src/plausibility.rs``). They are also kept on the result
    (``.warnings``)."""


def _warn_all(messages, stacklevel: int = 3) -> tuple[str, ...]:
    """Issue each message as a :class:`PlausibilityWarning` and return them as a tuple."""
    for message in messages:
        warnings.warn(message, PlausibilityWarning, stacklevel=stacklevel)
    return tuple(messages)


def _warn_implausible(native) -> tuple[str, ...]:
    return _warn_all(native.warnings(), stacklevel=4)


class Bearing:
    """A validated tilting-pad (or fixed-geometry) journal bearing.

    ``Bearing(definition)`` takes the bearing file's schema as a dict (or its JSON text);
    ``Bearing.from_file(path)`` reads a file. Unknown keys and values out of range raise
    :class:`tiltpad.InputError` (a ``ValueError``) naming the field path, for example
    ``invalid `pads.preload` = 1.5: allowed [0, 1)``.

    The definition is kept (:attr:`definition`, a deep copy) so that variants can be made with
    :meth:`with_changes`. :attr:`warnings` holds the plausibility warnings of the definition
    (each also issued as a :class:`PlausibilityWarning` when the bearing is made).
    """

    __slots__ = ("_native", "_definition", "_source", "warnings")

    def __init__(self, definition: Mapping[str, Any] | str):
        if isinstance(definition, str):
            text = definition
            parsed = None
        elif isinstance(definition, Mapping):
            parsed = json.loads(json.dumps(definition))  # a deep, JSON-clean copy
            try:
                text = json.dumps(parsed, allow_nan=False)
            except ValueError as e:
                raise _err("(bearing)", str(e), "finite numbers (JSON has no NaN or infinity)") from None
        else:
            raise TypeError(f"Bearing() takes a dict or JSON text, not {type(definition).__name__}")
        self._native = _native.NativeBearing(text)
        self._definition = parsed if parsed is not None else json.loads(text)
        self._source = None
        self.warnings = _warn_implausible(self._native)

    @classmethod
    def from_file(cls, path: str | os.PathLike) -> "Bearing":
        """Read and validate a bearing file (errors name the file, and line and column for JSON syntax)."""
        self = cls.__new__(cls)
        self._native = _native.NativeBearing.from_file(os.fspath(path))
        with open(path, encoding="utf-8") as f:
            self._definition = json.load(f)
        self._source = os.fspath(path)
        self.warnings = _warn_implausible(self._native)
        return self

    # --- the bearing ------------------------------------------------------------------------
    @property
    def definition(self) -> dict:
        """A copy of the bearing definition (the file schema)."""
        return json.loads(json.dumps(self._definition))

    @property
    def name(self) -> str:
        return self._native.name

    @property
    def clearance(self) -> float:
        """Machined pad clearance Cp [m]."""
        return self._native.clearance

    @property
    def radius(self) -> float:
        """Journal radius R [m]."""
        return self._native.radius

    @property
    def length(self) -> float:
        """Pad axial length L [m]."""
        return self._native.length

    @property
    def pad_count(self) -> int:
        return self._native.pad_count

    @property
    def speed_rpm(self) -> float | None:
        """The file's ``operating.speed_rpm`` (None without an operating section)."""
        op = self._native.operating
        return None if op is None else op[0]

    @property
    def load(self) -> np.ndarray | None:
        """The file's ``operating.load`` as [Wx, Wy] [N] (None without an operating section)."""
        op = self._native.operating
        return None if op is None else np.array(op[1])

    def with_changes(self, **changes: Any) -> "Bearing":
        """A new bearing with top-level fields replaced; dotted paths reach into sections,
        e.g. ``with_changes(pad_clearance=110e-6, **{"pads.preload": 0.3})``. The result is
        validated like any bearing."""
        d = self.definition
        for key, value in changes.items():
            target = d
            parts = key.split(".")
            for p in parts[:-1]:
                if not isinstance(target.get(p), dict):
                    raise _err(key, repr(value), f"a field of a section (`{p}` is not a section of this bearing)")
                target = target[p]
            target[parts[-1]] = value
        return Bearing(d)

    def __repr__(self) -> str:
        return f"tiltpad.Bearing({self.name!r}, {self.pad_count} pads, Cp = {self.clearance:.4g} m)"

    def __reduce__(self):
        # Pickled as its definition (for Dask and multiprocessing workers).
        return (Bearing, (self._definition,))

    # --- statics and coefficients -----------------------------------------------------------
    def equilibrium(self, speed_rpm: float | None = None, load: float | Sequence[float] | None = None) -> "Equilibrium":
        """The static equilibrium: journal position, per-pad tilt, pivot deflection, film,
        pressure, load, power and flows. ``speed_rpm`` defaults to the file's, ``load`` to the
        file's; a number acts along the file's load direction (as ``--load``), or give [Wx, Wy]."""
        p = self._native.point([], speed_rpm, load)
        _warn_all([w for w in p["warnings"] if w not in self.warnings])
        return Equilibrium._of(p)

    def coefficients(
        self,
        frequency_ratios: Iterable[float] = DEFAULT_RATIOS,
        speed_rpm: float | None = None,
        load: float | Sequence[float] | None = None,
    ) -> "Coefficients":
        """Equilibrium and the bearing's K(ω) and B(ω) at whirl ratios Λ = ω/Ω.

        Exactly the ratios given, in their order (the CLI adds 1 and sorts; here ask for 1.0
        for the synchronous values). The same numbers as ``tiltpad coefficients CONFIG
        --frequency-ratios ... --format json``. Returns :class:`Coefficients` with numpy
        arrays ``stiffness`` and ``damping`` of shape (n, 2, 2) [N/m, N s/m].
        """
        ratios = [float(r) for r in np.atleast_1d(np.asarray(list(frequency_ratios), dtype=float))]
        p = self._native.point(ratios, speed_rpm, load)
        # The bearing's own warnings were issued when it was made; here those of the operating
        # point (Sommerfeld number, minimum film, pressure, Reynolds number). All are on the result.
        _warn_all([w for w in p["warnings"] if w not in self.warnings])
        return Coefficients._of(p)

    def modes(self, speed_rpm=None, load=None, rotor=None, mass=None, cross_coupling=None) -> list[dict]:
        """See :func:`tiltpad.modes`."""
        return modes(self, speed_rpm=speed_rpm, load=load, rotor=rotor, mass=mass, cross_coupling=cross_coupling)

    def unbalance_response(
        self,
        speeds_rpm: Iterable[float],
        unbalance: float,
        model: str = "kc",
        load=None,
        rotor=None,
        mass=None,
    ) -> np.ndarray:
        """Steady unbalance response of a rigid rotor's journal at each speed (linear model
        ``"kc"`` or ``"synchronous"`` at that speed's equilibrium): complex amplitudes, shape
        (n, 2), of x and y [m] for the force m e Ω² (cos Ωt, sin Ωt)."""
        _warn_all(self._native.unbalance_warnings([float(s) for s in speeds_rpm], float(unbalance), _rotor_json(rotor), mass))
        r = np.array(
            self._native.unbalance_response([float(s) for s in speeds_rpm], float(unbalance), model, load, _rotor_json(rotor), mass)
        )
        return r[:, 0::2] + 1j * r[:, 1::2]


@dataclass(frozen=True)
class Equilibrium:
    """The bearing at static equilibrium (the CLI JSON's ``equilibrium`` block, as arrays per pad).

    ``x``, ``y`` [m]; ``eccentricity_ratio`` e/Cp; ``attitude_angle_deg``; per pad (arrays of
    length n_pads): ``tilt`` [rad], ``pivot_displacement`` [m], ``min_film`` [m],
    ``max_pressure`` [Pa], ``pad_load`` [N], ``unloaded`` (bool), ``pad_stiffness`` and
    ``pad_damping`` (n_pads, 4, 4) in (x, y, δ, ξ); ``power_loss`` [W], ``flow`` dict [m³/s],
    ``load`` [Wx, Wy] [N], ``speed_rpm``; ``pads``: the CLI's per-pad dicts.
    """

    x: float
    y: float
    eccentricity_ratio: float
    attitude_angle_deg: float
    iterations: int
    power_loss: float
    flow: dict
    speed_rpm: float
    load: np.ndarray
    sommerfeld: float | None
    tilt: np.ndarray
    pivot_displacement: np.ndarray
    min_film: np.ndarray
    max_pressure: np.ndarray
    pad_load: np.ndarray
    unloaded: np.ndarray
    pad_stiffness: np.ndarray
    pad_damping: np.ndarray
    pads: list = field(repr=False)
    thermal_iterations: int | None = None
    #: The plausibility warnings of the bearing at this operating point (the CLI JSON's ``warnings``).
    warnings: tuple = ()

    @staticmethod
    def _of(p: dict) -> "Equilibrium":
        e, op = p["equilibrium"], p["operating"]
        pads = e["pads"]
        col = lambda k, dt=float: np.array([q[k] for q in pads], dtype=dt)  # noqa: E731
        return Equilibrium(
            x=e["x"],
            y=e["y"],
            eccentricity_ratio=e["eccentricity_ratio"],
            attitude_angle_deg=e["attitude_angle_deg"],
            iterations=e["iterations"],
            power_loss=e["power_loss"],
            flow=e["flow"],
            speed_rpm=op["speed_rpm"],
            load=np.array(op["load"]),
            sommerfeld=op["sommerfeld"],
            tilt=col("tilt"),
            pivot_displacement=col("pivot_displacement"),
            min_film=col("min_film"),
            max_pressure=col("max_pressure"),
            pad_load=col("load"),
            unloaded=col("unloaded", bool),
            pad_stiffness=np.array([q["stiffness"] for q in pads]).reshape(-1, 4, 4),
            pad_damping=np.array([q["damping"] for q in pads]).reshape(-1, 4, 4),
            pads=pads,
            thermal_iterations=e["thermal_iterations"],
            warnings=tuple(p["warnings"]),
        )


@dataclass(frozen=True)
class Coefficients:
    """Bearing coefficients at whirl ratios: ``frequency_ratios`` (n,), ``stiffness`` and
    ``damping`` (n, 2, 2) [N/m, N s/m], ``stiffness_dimensionless`` = K Cp/W and
    ``damping_dimensionless`` = B Cp Ω/W (None at zero load), ``equilibrium``, ``speed_rpm``,
    ``load`` [Wx, Wy], ``sommerfeld``, ``reynolds_number``."""

    frequency_ratios: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    stiffness_dimensionless: np.ndarray | None
    damping_dimensionless: np.ndarray | None
    equilibrium: Equilibrium
    speed_rpm: float
    load: np.ndarray
    sommerfeld: float | None
    reynolds_number: float
    #: The plausibility warnings of the bearing at this operating point (the CLI JSON's ``warnings``).
    warnings: tuple = ()

    @property
    def whirl(self) -> np.ndarray:
        """Whirl frequencies ω = Λ Ω [rad/s]."""
        return self.frequency_ratios * self.speed_rpm * math.pi / 30.0

    @staticmethod
    def _of(p: dict) -> "Coefficients":
        c, op = p["coefficients"], p["operating"]
        as3 = lambda v: None if v is None else np.array(v, dtype=float).reshape(-1, 2, 2)  # noqa: E731
        return Coefficients(
            frequency_ratios=np.array(c["frequency_ratio"], dtype=float),
            stiffness=as3(c["stiffness"]),
            damping=as3(c["damping"]),
            stiffness_dimensionless=as3(c.get("stiffness_dimensionless")),
            damping_dimensionless=as3(c.get("damping_dimensionless")),
            equilibrium=Equilibrium._of(p),
            speed_rpm=op["speed_rpm"],
            load=np.array(op["load"]),
            sommerfeld=op["sommerfeld"],
            reynolds_number=op["reynolds_number"],
            warnings=tuple(p["warnings"]),
        )


def modes(bearing: Bearing, speed_rpm=None, load=None, rotor=None, mass=None, cross_coupling=None) -> list[dict]:
    """Damped natural frequencies, log decrements and the API 617 level-I threshold
    cross-coupling of the rotor on ``bearing``, for the synchronous and the KC bearing models:
    the list ``tiltpad modes CONFIG --format json`` prints (one dict per model with ``model``,
    ``modes`` [{frequency_hz, frequency_rpm, log_decrement, eigenvalue, station, whirl,
    major_axis_deg, roundness, direction}], ``overdamped``, ``threshold_cross_coupling``).

    ``rotor``: a dict like the file's ``"rotor"`` section (default: the file's); ``mass`` a rigid
    rotor's mass [kg]; ``cross_coupling`` Q [N/m] (as ``--rotor``, ``--mass``,
    ``--cross-coupling``).
    """
    return bearing._native.modes(speed_rpm, load, _rotor_json(rotor), mass, cross_coupling)


def _forces(forces) -> list[tuple[int, float, float, float]]:
    """Harmonic journal forces: dicts {axis: "x"|"y", amplitude [N], frequency [Hz],
    phase_deg} or tuples (axis, amplitude, frequency[, phase_deg])."""
    out = []
    for k, f in enumerate(forces or ()):
        if isinstance(f, Mapping):
            unknown = set(f) - {"axis", "amplitude", "frequency", "phase_deg"}
            if unknown:
                raise _err(f"forces[{k}]", sorted(unknown), "the keys axis, amplitude, frequency, phase_deg")
            axis, amp, freq, ph = f.get("axis"), f.get("amplitude"), f.get("frequency"), f.get("phase_deg", 0.0)
        else:
            t = tuple(f)
            if len(t) not in (3, 4):
                raise _err(f"forces[{k}]", repr(f), "(axis, amplitude, frequency[, phase_deg])")
            axis, amp, freq = t[:3]
            ph = t[3] if len(t) == 4 else 0.0
        if axis not in ("x", "y", 0, 1):
            raise _err(f"forces[{k}].axis", repr(axis), '"x" or "y"')
        try:
            out.append((0 if axis in ("x", 0) else 1, float(amp), float(freq), math.radians(float(ph))))
        except (TypeError, ValueError):
            raise _err(f"forces[{k}]", repr(f), "numbers for amplitude, frequency, phase_deg") from None
    return out


def _profile(speed_profile):
    if speed_profile is None:
        return None
    try:
        return [(float(t), float(r)) for t, r in speed_profile]
    except (TypeError, ValueError):
        raise _err("speed_profile", repr(speed_profile), "[(t0, rpm0), (t1, rpm1), ...]") from None


class Simulation:
    """A stepping time-domain simulation (the core's ``Simulation``), as ``tiltpad simulate``
    builds it.

    ``Simulation(bearing, model="nonlinear"|"kc"|"synchronous"|"tabulated", speed_rpm=None,
    speed_profile=None, load=None, rotor=None, mass=None, unbalance=None, cross_coupling=None,
    forces=(), external=None, rtol=1e-6, integrator="ros34pw2")`` starts at the static
    equilibrium. ``speed_profile`` is [(t, rpm), ...] (piecewise linear); ``forces`` harmonic
    journal forces (see :func:`simulate`); ``external`` a constant journal force [Fx, Fy].

    ``Simulation.bearing_element(bearing, ...)`` makes a bearing element for a host's rotor:
    the host sets the journal with :meth:`set_journal` or :meth:`advance_element` and reads the
    film force.

    ``step(dt)`` advances exactly dt; ``outputs()`` gives the current values; ``state()`` is
    everything that shapes the future as a JSON string, and ``set_state(s)`` restores it (the
    run continues bit-identically); ``set_inputs(...)`` changes speed, loads or forces between
    steps.
    """

    def __init__(self, bearing: Bearing, model: str = "nonlinear", speed_rpm=None, speed_profile=None, load=None,
                 rotor=None, mass=None, unbalance=None, cross_coupling=None, forces=(), external=None,
                 rtol: float = 1e-6, integrator: str = "ros34pw2", *, _element: bool = False,
                 _matrices: str | None = None, _others: Sequence[Bearing] = ()):
        if not isinstance(bearing, Bearing):
            raise TypeError("Simulation() takes a tiltpad.Bearing")
        self.bearing = bearing
        self._sim = _native.NativeSimulation(
            bearing._native, model, speed_rpm, _profile(speed_profile), load, _rotor_json(rotor), mass, unbalance,
            cross_coupling, _forces(forces), None if external is None else [float(v) for v in external],
            rtol, integrator, _element, _matrices, [o._native for o in _others],
        )
        #: Plausibility warnings of the bearing and the rotor (an unbalance in kg, ...), each
        #: also issued as a PlausibilityWarning (the rotor's here, the bearing's when it was made).
        self.warnings = bearing.warnings + _warn_all(self._sim.warnings(), stacklevel=3)

    @classmethod
    def bearing_element(cls, bearing: Bearing, model: str = "nonlinear", speed_rpm=None, speed_profile=None,
                        load=None, rtol: float = 1e-6, integrator: str = "ros34pw2") -> "Simulation":
        """A bearing element: pads start at the static equilibrium under ``load``; the caller
        owns the journal (bearing frame, absolute position [m] and velocity [m/s])."""
        return cls(bearing, model, speed_rpm, speed_profile, load, rtol=rtol, integrator=integrator, _element=True)

    def step(self, dt: float) -> None:
        """Advance exactly ``dt`` seconds; a stop raises :class:`SimulationStopped` and keeps the last valid state."""
        self._sim.step(float(dt))

    def set_journal(self, journal: Sequence[float]) -> None:
        """Bearing element: journal [x, y, vx, vy] (outputs re-evaluated)."""
        self._sim.set_journal([float(v) for v in journal])

    def advance_element(self, journal: Sequence[float], dt: float, end_velocity=None) -> tuple[float, float]:
        """Bearing element in one call: place the journal [x, y, vx, vy], advance ``dt`` (the
        journal moving on at that velocity), return the film force (Fx, Fy) at the end.

        ``end_velocity`` [vx, vy]: evaluate the force at the end with this journal velocity
        (pass the mid-step velocity in ``journal``): second order in the step instead of first."""
        ev = None if end_velocity is None else [float(v) for v in end_velocity]
        return self._sim.advance_element([float(v) for v in journal], float(dt), ev)

    def set_inputs(self, speed_rpm=None, speed_profile=None, static_load=None, external=None, forces=None) -> None:
        """Change inputs for the coming steps (the others kept); checked as a whole."""
        self._sim.set_inputs(speed_rpm, _profile(speed_profile), None if static_load is None else list(static_load),
                             None if external is None else list(external), None if forces is None else _forces(forces))

    def outputs(self) -> dict:
        """time, speed_rpm, angle, journal [x, y, vx, vy], disk, force [Fx, Fy], tilt, tilt_rate,
        pivot, pivot_rate, pad_loads (numpy arrays per pad), min_film, max_pressure."""
        o = self._sim.outputs()
        for k in ("journal", "force", "tilt", "tilt_rate", "pivot", "pivot_rate", "pad_loads"):
            o[k] = np.array(o[k], dtype=float)
        if o["disk"] is not None:
            o["disk"] = np.array(o["disk"], dtype=float)
        return o

    def state(self) -> str:
        """The state (time, rotor angle, journal, disk, pads, integrator memory) as JSON text."""
        return self._sim.state()

    def set_state(self, state: str) -> None:
        """Restore a state saved by :meth:`state` of a simulation of the same bearing, rotor,
        model and integrator."""
        self._sim.set_state(state)

    def force_jacobian(self) -> np.ndarray:
        """∂(Fx, Fy)/∂(x, y, ẋ, ẏ) of the film force at the current state, (2, 4)."""
        return np.array(self._sim.force_jacobian())

    @property
    def time(self) -> float:
        return self._sim.time

    @property
    def evaluations(self) -> int:
        """Bearing evaluations so far."""
        return self._sim.evaluations

    @property
    def equilibrium_position(self) -> np.ndarray:
        """The static equilibrium [x, y] [m] the simulation started from."""
        x, y, _ = self._sim.equilibrium
        return np.array([x, y])

    def run(self, duration: float, output_interval: float = 1e-4) -> "SimulationResult":
        """Advance ``duration`` seconds and return rows every ``output_interval`` (the current
        state first), as :func:`simulate` does."""
        raw, n, stop = self._sim.run(float(duration), float(output_interval))
        cols = self._sim.columns
        data = np.frombuffer(raw, dtype=np.float64).reshape(n, len(cols)).copy()
        result = SimulationResult(cols, data, self._sim.pad_count, None if stop is None else stop[0], self.warnings)
        if stop is not None:
            err = _native.SimulationStopped(stop[0])
            err.time = stop[1]
            err.result = result
            raise err
        return result


class SimulationResult:
    """Rows of a simulation, the columns of ``tiltpad simulate``'s CSV as numpy arrays.

    ``result["x"]`` or ``result.x`` is one column; ``result.tilt``, ``result.tilt_rate`` and
    ``result.pivot`` are (rows, n_pads) (with several bearings ``result.pads("tilt", bearing=NODE)``); ``result.disk`` (rows, 4) for a Jeffcott rotor (else
    None); ``result.data`` all columns (rows, n_columns) in the order of ``result.columns``.
    """

    def __init__(self, columns: list[str], data: np.ndarray, pads: int, stopped: str | None = None,
                 warnings: tuple = ()):
        self.columns = list(columns)
        #: The plausibility warnings of the bearing and rotor the run was made with.
        self.warnings = tuple(warnings)
        self.data = data
        self.pad_count = pads
        self.stopped = stopped
        self._index = {c: i for i, c in enumerate(self.columns)}

    def __getitem__(self, name: str) -> np.ndarray:
        return self.data[:, self._index[name]]

    def __getattr__(self, name: str):
        if name.startswith("_"):
            raise AttributeError(name)
        index = self.__dict__.get("_index", {})
        if name in index:
            return self.data[:, index[name]]
        if name in ("tilt", "tilt_rate", "pivot"):
            return self.pads(name)
        if name == "disk":
            return self.data[:, [index[c] for c in ("disk_x", "disk_y", "disk_vx", "disk_vy")]] if "disk_x" in index else None
        raise AttributeError(f"no column {name!r}; columns: {', '.join(self.columns)}")

    @property
    def bearing_nodes(self) -> list[int]:
        """The nodes of the bearings of a rotor of matrices on several bearings (their columns are
        prefixed ``bNODE_``), in order; empty for one bearing."""
        nodes = {int(c[1:].split("_", 1)[0]) for c in self.columns if c.startswith("b") and c.endswith("_fx")
                 and c[1:].split("_", 1)[0].isdigit()}
        return sorted(nodes)

    def pads(self, quantity: str = "tilt", bearing: int | None = None) -> np.ndarray:
        """(rows, n_pads) of a pad quantity, ``"tilt"``, ``"tilt_rate"`` or ``"pivot"``: of the
        bearing, or with several bearings of the one at node ``bearing`` (columns
        ``bNODE_padP_QUANTITY``). ``result.tilt`` is ``result.pads("tilt")``."""
        if quantity not in ("tilt", "tilt_rate", "pivot"):
            raise ValueError(f"quantity {quantity!r}: one of 'tilt', 'tilt_rate', 'pivot'")
        nodes = self.bearing_nodes
        if bearing is None:
            if nodes:
                raise ValueError(f"this run has bearings at nodes {nodes}: name one, "
                                 f"result.pads({quantity!r}, bearing={nodes[0]})")
            prefix = ""
        elif bearing in nodes:
            prefix = f"b{bearing}_"
        else:
            raise ValueError(f"bearing={bearing!r}: this run's bearings are at nodes {nodes}" if nodes
                             else f"bearing={bearing!r}: this run has one bearing (leave bearing out)")
        columns = []
        while f"{prefix}pad{len(columns) + 1}_{quantity}" in self._index:
            columns.append(f"{prefix}pad{len(columns) + 1}_{quantity}")
        if not columns:
            # A model without the quantity (the synchronous model has no pad states).
            raise AttributeError(f"no {quantity} columns in this run (model without pad states?); "
                                 f"columns: {', '.join(self.columns)}")
        return np.stack([self[c] for c in columns], axis=1)

    def __len__(self) -> int:
        return self.data.shape[0]

    def __repr__(self) -> str:
        return f"SimulationResult({len(self)} rows x {len(self.columns)} columns)"


def simulate(bearing: Bearing | None = None, duration: float = 0.0, speed_rpm=None, speed_profile=None,
             model: str = "nonlinear", rotor=None, mass=None, unbalance=None, cross_coupling=None, forces=(), load=None,
             output_interval: float = 1e-4, rtol: float = 1e-6, integrator: str = "ros34pw2",
             bearings=None) -> SimulationResult:
    """``tiltpad simulate`` from Python: start at the static equilibrium and integrate for
    ``duration`` seconds, a row every ``output_interval`` (the start included).

    ``speed_rpm`` constant (default the file's) or ``speed_profile`` [(t, rpm), ...];
    ``model`` "nonlinear", "kc", "synchronous" or "tabulated"; ``rotor`` a dict like the file's ``"rotor"``
    section (default the file's), ``mass`` a rigid rotor's mass, ``unbalance`` m e [kg m],
    ``cross_coupling`` Q [N/m]; ``forces`` harmonic journal forces, each
    ``{"axis": "x", "amplitude": N, "frequency": Hz, "phase_deg": 0}`` or ``("x", N, Hz[, deg])``
    (as ``--force x:N:Hz:deg``); ``load`` the static load (number along the file's load
    direction or [Wx, Wy]); ``rtol`` and ``integrator`` ("ros34pw2" or "dopri5") as the flags.

    A rotor of matrices: ``rotor`` a dict ``{"matrices": {dofs, mass, stiffness, damping,
    gyroscopic}, "unbalance": [{"node", "magnitude", "phase_deg"}], "gravity": [gX, gY], "loads":
    [...], "cross_coupling": Q, "cross_coupling_node": n}`` (``tiltpad.ross.rotor`` exports the
    first three) and ``bearings={node: Bearing, ...}``, one or more bearings, each with its own
    film and pads, the lowest node's the journal (the rotor's statics load them; no ``bearing``,
    ``load``, ``mass``, ``unbalance`` or ``cross_coupling`` arguments). On several bearings the
    columns are those of ``tiltpad simulate`` on a machine file with several bearings
    (``node0_x``, ..., ``b0_fx``, ``b2_min_film``, ...).

    Returns :class:`SimulationResult`. A stop (film collapse) raises
    :class:`SimulationStopped` with the rows reached as ``.result``.
    """
    if bearings is not None:
        return _simulate_matrices(rotor, bearings, duration, speed_rpm, speed_profile, model, forces, output_interval,
                                  rtol, integrator)
    sim = Simulation(bearing, model, speed_rpm, speed_profile, load, rotor, mass, unbalance, cross_coupling, forces,
                     None, rtol, integrator)
    return sim.run(duration, output_interval)


def _simulate_matrices(rotor, bearings, duration, speed_rpm, speed_profile, model, forces, output_interval, rtol,
                       integrator) -> SimulationResult:
    """A rotor of matrices on its tiltpad bearings (see :func:`simulate`)."""
    if not isinstance(rotor, Mapping) or "matrices" not in rotor:
        raise _err("rotor", type(rotor).__name__, "a rotor of matrices {'matrices': ..., 'gravity': ..., "
                   "'unbalance': ...} (tiltpad.ross.rotor's export) with bearings={node: Bearing}")
    if not isinstance(bearings, Mapping) or len(bearings) == 0:
        raise _err("bearings", type(bearings).__name__ if not isinstance(bearings, Mapping) else "none",
                   "{node: Bearing, ...}: a tiltpad bearing at one or more nodes of the rotor")
    try:
        nodes = sorted(((int(n), b) for n, b in bearings.items()), key=lambda nb: nb[0])
    except (TypeError, ValueError):
        raise _err("bearings", list(bearings), "node numbers (ints) as keys") from None
    for n, b in nodes:
        if not isinstance(b, Bearing):
            raise _err(f"bearings[{n}]", type(b).__name__, "a tiltpad.Bearing")
    spec = {k: v for k, v in rotor.items() if k not in ("bearing_nodes", "bearing_node")}
    # In node order: the first (lowest) node's bearing is the journal, the others follow.
    if len(nodes) == 1:
        spec["bearing_node"] = nodes[0][0]
    else:
        spec["bearing_nodes"] = [n for n, _ in nodes]
    sim = Simulation(nodes[0][1], model, speed_rpm, speed_profile, forces=forces, rtol=rtol, integrator=integrator,
                     _matrices=json.dumps(spec), _others=[b for _, b in nodes[1:]])
    return sim.run(duration, output_interval)

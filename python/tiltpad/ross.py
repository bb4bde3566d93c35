"""tiltpad bearings in ROSS (ross-rotordynamics 2.3.0): linear bearing elements over speed, and
nonlinear tilting-pad bearings inside ROSS's own Newmark time integration.

Frames. tiltpad's X is along the bearing's static load and Y 90 deg ahead of it in the direction
of rotation; ROSS's journal turns from +x towards +y (its unbalance force is
m e Ω² (cos Ωt, sin Ωt)). With the load along ROSS's −y (gravity, as ROSS's own examples put
it) the two frames are related by

    X = −y_ROSS,   Y = x_ROSS,

so ``k_xx(ROSS) = K_YY``, ``k_yy = K_XX``, ``k_xy = −K_YX``, ``k_yx = −K_XY`` (the same for the
damping): ``K_ROSS = Tᵀ K T`` with ``T = [[0, −1], [1, 0]]``. ``load_angle_deg`` moves the load
elsewhere (the angle of the load in ROSS's x–y plane; −90 = −y).

Units: SI throughout, as ROSS takes plain numbers (speeds in rad/s, forces in N, m, N/m, N s/m).
"""

from __future__ import annotations

import math
from typing import Callable, Mapping, Sequence

import numpy as np

from .core import Bearing, Simulation


#: Newmark parameters to pass to ``run_time_response`` with nonlinear bearings:
#: ``rotor.run_time_response(speed, F, t, method="newmark", add_to_RHS=rhs, **tiltpad.ross.NEWMARK)``.
#: ROSS's default (γ = 1/2, β = 1/4, the trapezoidal rule) does not damp modes it cannot
#: resolve; a journal node between a stiff shaft and the film is one, and its step-to-step
#: ringing, fed back through the nonlinear film force, shifted the orbit by 10 % (measured on
#: the rigid-rotor test). γ = 0.8 with β = (γ + 1/2)²/4 keeps Newmark unconditionally stable
#: and damps those modes (Hughes, *The Finite Element Method*, 1987, §9.1.2: algorithmic damping
#: for γ > 1/2), at a period and damping error of O((γ − 1/2) ω Δt) on the resolved ones
#: (3e-3 at 116 Hz and Δt = 2e-5 s).
NEWMARK = {"gamma": 0.8, "beta": 0.4225}


def _frame(load_angle_deg: float) -> np.ndarray:
    """T with q_tiltpad = T q_ROSS: X along the load, Y 90 deg ahead of it (ROSS's rotation sense)."""
    a = math.radians(load_angle_deg)
    ex = np.array([math.cos(a), math.sin(a)])  # X in ROSS coordinates
    ey = np.array([-math.sin(a), math.cos(a)])  # Y: X turned +90 deg, from +x towards +y
    return np.vstack([ex, ey])


def coefficients_over_speed(bearing: Bearing, speeds_rpm: Sequence[float], whirl_ratio=1.0, load=None,
                            load_angle_deg: float = -90.0) -> dict:
    """K and C in ROSS's frame at each speed: arrays ``kxx, kxy, kyx, kyy, cxx, ...`` (one value
    per speed) and ``frequency`` [rad/s]. ``whirl_ratio`` is one Λ = ω/Ω for all speeds, a
    sequence (one per speed), or a callable of the speed [rpm] giving Λ: the KC-reduced
    coefficients at that whirl (1.0 = synchronous)."""
    speeds = [float(s) for s in speeds_rpm]
    if callable(whirl_ratio):
        ratios = [float(whirl_ratio(s)) for s in speeds]
    else:
        ratios = list(np.broadcast_to(np.asarray(whirl_ratio, dtype=float), (len(speeds),)))
    t = _frame(load_angle_deg)
    out = {k: [] for k in ("kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy")}
    for s, r in zip(speeds, ratios):
        c = bearing.coefficients([r], speed_rpm=s, load=load)
        k = t.T @ c.stiffness[0] @ t
        b = t.T @ c.damping[0] @ t
        for name, m in (("k", k), ("c", b)):
            out[name + "xx"].append(m[0, 0])
            out[name + "xy"].append(m[0, 1])
            out[name + "yx"].append(m[1, 0])
            out[name + "yy"].append(m[1, 1])
    result = {k: np.array(v) for k, v in out.items()}
    result["frequency"] = np.array(speeds) * math.pi / 30.0
    result["whirl_ratio"] = np.array(ratios)
    return result


def bearing_element(bearing: Bearing, n: int, speeds_rpm: Sequence[float], whirl_ratio=1.0, load=None,
                    tag: str | None = None, load_angle_deg: float = -90.0, **kwargs):
    """A ROSS ``BearingElement`` at node ``n`` with tiltpad's coefficients at each speed.

    ``speeds_rpm``: the speeds ROSS interpolates between (its ``frequency`` argument, here in
    rpm; at least two, covering the speeds of the analyses). ``whirl_ratio``: 1.0 for the
    synchronous coefficients, or the KC-reduced ones at Λ = ω/Ω, e.g. the rotor's first mode
    over the running speed (a number, one per speed, or a callable of the speed in rpm).
    ``load``: as :meth:`tiltpad.Bearing.coefficients` (default the file's), the same at every
    speed. Further keyword arguments go to ``BearingElement`` (``n_link``, ``scale_factor``, ...).

    ROSS then runs its modal, Campbell, stability and unbalance analyses with these
    coefficients (interpolated over speed, linearly between the given speeds).
    """
    import ross as rs

    c = coefficients_over_speed(bearing, speeds_rpm, whirl_ratio, load, load_angle_deg)
    args = {k: c[k] for k in ("kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy")}
    if len(c["frequency"]) == 1:
        args = {k: float(v[0]) for k, v in args.items()}
        frequency = None
    else:
        frequency = c["frequency"]
    return rs.BearingElement(n=n, frequency=frequency, tag=tag or f"tiltpad bearing {n}", **args, **kwargs)


def equivalent_rotor(bearing_left, bearing_right, rotor: Mapping, span: float = 1.0, shaft_diameter: float = 0.05):
    """The ROSS rotor that is tiltpad's rotor model (the bearing file's ``"rotor"`` section) on
    two bearings: a disk at mid-span of a massless shaft between nodes 0 and 2, the bearing
    elements at nodes 0 and 2.

    - ``{"kind": "jeffcott", "disk_mass": Md, "shaft_stiffness": ks, "journal_mass": mj}``: the
      shaft's Euler–Bernoulli mid-span stiffness 48 E I / L³ = ks (shear and gyroscopics off,
      density 1 kg/m³: a massless shaft), thin disks of mass mj at the journals; one tiltpad bearing of the symmetric Jeffcott model is one of these two.
    - ``{"kind": "rigid", "mass": m}`` (the mass per bearing): a disk of 2 m on a shaft 1e5
      times stiffer than the bearings would need to move it.

    The disk's diametral inertia is small (its rocking modes lie far above the translational
    ones); ``bearing_left``/``bearing_right`` are ROSS bearing elements with ``n`` 0 and 2.
    """
    import ross as rs

    kind = rotor.get("kind")
    if kind == "jeffcott":
        md, ks, mj = float(rotor["disk_mass"]), float(rotor["shaft_stiffness"]), float(rotor["journal_mass"])
    elif kind == "rigid":
        md, ks, mj = 2.0 * float(rotor["mass"]), 1e12, 0.0
    else:
        raise ValueError(f"invalid `rotor.kind` = {kind!r}: allowed \"rigid\" or \"jeffcott\"")
    inertia = math.pi * shaft_diameter**4 / 64.0
    modulus = ks * span**3 / (48.0 * inertia)
    # A shaft of negligible mass (the tiltpad models' shafts are massless).
    material = rs.Material(name="tiltpad_massless_shaft", rho=1.0, E=modulus, Poisson=0.3)
    shaft = [
        rs.ShaftElement(L=span / 2, idl=0.0, odl=shaft_diameter, material=material, n=i,
                        shear_effects=False, rotary_inertia=True, gyroscopic=False)
        for i in range(2)
    ]
    disks = [rs.DiskElement(n=1, m=md, Id=md * span**2 / 12.0, Ip=1e-6 * md * span**2)]
    # The journals' masses as thin disks at the bearing nodes (a ROSS PointMass is a node of its
    # own, for a bearing's support, not a mass on the shaft).
    if mj > 0:
        disks += [rs.DiskElement(n=n, m=mj, Id=1e-6 * mj * span**2, Ip=1e-6 * mj * span**2) for n in (0, 2)]
    return rs.Rotor(shaft, disks, [bearing_left, bearing_right])


class NonlinearBearings:
    """The ``add_to_RHS`` callable of ROSS's ``run_time_response(..., method="newmark")``: at each
    ROSS time step every bearing gets its node's displacement and velocity, advances its pads
    (tiltpad's nonlinear model, Reynolds solved at every evaluation) over the step, and returns
    its film force.

    ROSS's displacements are measured from the static equilibrium (its linear model's origin),
    so the journal sits at tiltpad's static equilibrium plus the ROSS displacement, and the force
    returned is the film force plus the static load: zero at rest.

    ``subtract_linear`` (default True): if the rotor has a bearing element at a node (as a model
    built with :func:`bearing_element`), its linear force is added back, −(K q + C q̇) undone, so
    that ROSS's implicit matrices keep the linear bearing (stable steps) and the explicit part
    is only the difference between the nonlinear film and its linearisation. Without a bearing
    element at the node the whole film force is explicit and the step must resolve the film's
    stiffness on the node mass.

    ``load``: the static load [N] in tiltpad's frame (a number along X or [Wx, Wy]), one for all
    bearings or a mapping node → load (e.g. :func:`bearing_loads` of the rotor's export: the
    weight's share of each bearing); default each bearing file's.

    ``speed_profile`` [(t, rpm), ...] (piecewise linear, t from the time response's start, as
    :func:`tiltpad.simulate`'s): a run-up. The films then turn at the profile's speed at each
    step (``speed_rpm`` is ignored; the pads start at the equilibrium at the profile's first
    speed), and a bearing element whose coefficients vary with speed is subtracted at the
    profile's speed at the step's end, as ROSS's Newmark assembles its K(speed[step]) and
    C(speed[step]) (pass ROSS the speed array ``speed_at(profile, t)``). Bearing elements of
    constant coefficients keep ROSS's matrices constant (its fast path).

    Call :meth:`reset` (or make a new one) before another time response. ``history`` holds
    each bearing's pads and minimum film after every step when ``record=True``.
    """

    def __init__(self, rotor, bearings: Mapping[int, Bearing], speed_rpm: float | None = None, load=None,
                 load_angle_deg: float = -90.0, subtract_linear: bool = True, rtol: float = 1e-6,
                 record: bool = False, model: str = "nonlinear", speed_profile=None):
        self.rotor = rotor
        self.speed_profile = None if speed_profile is None else [(float(a), float(r)) for a, r in speed_profile]
        if self.speed_profile is None and speed_rpm is None:
            raise ValueError("nonlinear_bearings: give speed_rpm or speed_profile")
        self.speed_rpm = float(self.speed_profile[0][1] if self.speed_profile is not None else speed_rpm)
        self.omega = self.speed_rpm * math.pi / 30.0
        self.frame = _frame(load_angle_deg)
        self.record = record
        self._spec = dict(bearings)
        self._load = load
        self._rtol = rtol
        self._model = model
        self.ndof = rotor.ndof
        self.number_dof = rotor.number_dof
        self.linear = {}
        self._varying = {}
        if subtract_linear:
            for brg in rotor.bearing_elements:
                if brg.n in self._spec and brg.n_link is None:
                    k = np.asarray(brg.K(self.omega))[:2, :2]
                    c = np.asarray(brg.C(self.omega))[:2, :2]
                    self.linear[brg.n] = (np.array(k, dtype=float), np.array(c, dtype=float))
                    if self.speed_profile is not None and getattr(brg, "frequency", None) is not None:
                        self._varying[brg.n] = brg
        self.reset()

    def _load_of(self, node):
        if isinstance(self._load, Mapping):
            return self._load[node]
        return self._load

    def reset(self) -> None:
        """Pads back to the static equilibrium, for a new time response."""
        self.elements = {}
        for node, b in self._spec.items():
            load = self._load_of(node)
            if self.speed_profile is not None:
                e = Simulation.bearing_element(b, model=self._model, speed_profile=self.speed_profile, load=load,
                                               rtol=self._rtol)
            else:
                e = Simulation.bearing_element(b, model=self._model, speed_rpm=self.speed_rpm, load=load,
                                               rtol=self._rtol)
            w = b.load if load is None else None
            if w is None:
                # The static load as the element resolved it: the film carries −W at equilibrium.
                w = -np.asarray(e.outputs()["force"])
            self.elements[node] = (e, e.equilibrium_position, np.asarray(w, dtype=float))
        self.history = {node: [] for node in self._spec}
        self.last_step = 0

    def __call__(self, step, time_step=None, disp_resp=None, velc_resp=None, accl_resp=None, **_):
        dt = float(time_step)
        rhs = np.zeros(self.ndof)
        t = self.frame
        for node, (elem, eq, w) in self.elements.items():
            i = self.number_dof * node
            q = np.array([disp_resp[i], disp_resp[i + 1]])
            v = np.array([velc_resp[i], velc_resp[i + 1]])
            # ROSS hands over the state at the start of its step and applies the force at its
            # end: the journal is moved over the step at the start velocity (the hold of a
            # co-simulation master) and the film force taken where that leaves it. (Extrapolating
            # with ROSS's acceleration instead is second order in principle, but Newmark's
            # undamped high-frequency shaft modes make that acceleration noisy: measured
            # unstable on the rigid-rotor case.)
            qt, vt = t @ q, t @ v
            fx, fy = elem.advance_element([eq[0] + qt[0], eq[1] + qt[1], vt[0], vt[1]], dt)
            f = t.T @ (np.array([fx, fy]) + w)
            if node in self.linear:
                if node in self._varying:
                    w_end = speed_at(self.speed_profile, elem.time) * math.pi / 30.0
                    brg = self._varying[node]
                    k = np.asarray(brg.K(w_end), dtype=float)[:2, :2]
                    c = np.asarray(brg.C(w_end), dtype=float)[:2, :2]
                else:
                    k, c = self.linear[node]
                # ROSS's implicit step applies -(K q + C q') of this element at the step's end:
                # added back at the same predicted state, the explicit part is the remainder.
                f = f + k @ (q + v * dt) + c @ v
            rhs[i] += f[0]
            rhs[i + 1] += f[1]
            if self.record:
                o = elem.outputs()
                self.history[node].append((elem.time, o["min_film"], o["tilt"].copy()))
        self.last_step = step
        return rhs


def nonlinear_bearings(rotor, bearings: Mapping[int, Bearing], speed_rpm: float | None = None,
                       **kwargs) -> NonlinearBearings:
    """The ``add_to_RHS`` callable for ROSS's Newmark time response with nonlinear tiltpad
    bearings at the given nodes; see :class:`NonlinearBearings` (keyword arguments ``load``
    (one, or node → load), ``load_angle_deg``, ``subtract_linear``, ``rtol``, ``record``,
    ``speed_profile`` (a run-up, in place of ``speed_rpm``), and ``model``: "nonlinear"
    (default), or tiltpad's linear "kc" (pad DOFs kept) or "synchronous" models).

    >>> rhs = tiltpad.ross.nonlinear_bearings(rotor, {0: b, 2: b}, 7000)     # doctest: +SKIP
    >>> r = rotor.run_time_response(speed, F, t, method="newmark", add_to_RHS=rhs,
    ...                             **tiltpad.ross.NEWMARK)                  # doctest: +SKIP

    Pass :data:`NEWMARK` (algorithmic damping of the unresolved shaft modes): with ROSS's
    default trapezoidal rule the large-orbit response was 10 % off.
    """
    return NonlinearBearings(rotor, bearings, speed_rpm, **kwargs)


def speed_at(speed_profile, t):
    """The speed [rpm] of a piecewise-linear profile [(t, rpm), ...] at time(s) ``t`` (held
    constant before the first point and after the last, as tiltpad's core does)."""
    ts = np.array([p[0] for p in speed_profile], dtype=float)
    rs_ = np.array([p[1] for p in speed_profile], dtype=float)
    return np.interp(t, ts, rs_)


def rotor_angle(speed_profile, t):
    """The rotor angle φ(t) = ∫₀ᵗ Ω dt [rad] of a piecewise-linear profile (exact: the
    integral of each linear piece), and Ω̇ [rad/s²], at the times ``t``."""
    ts = np.array([p[0] for p in speed_profile], dtype=float)
    w = np.array([p[1] for p in speed_profile], dtype=float) * math.pi / 30.0
    t = np.asarray(t, dtype=float)
    # Knots with the constant ends: before ts[0] and after ts[-1] the speed is held.
    knots = np.concatenate([[min(0.0, ts[0])], ts, [max(ts[-1], t.max(initial=0.0))]])
    speeds = np.concatenate([[w[0]], w, [w[-1]]])
    cum = np.concatenate([[0.0], np.cumsum(np.diff(knots) * 0.5 * (speeds[1:] + speeds[:-1]))])
    k = np.clip(np.searchsorted(knots, t, side="right") - 1, 0, len(knots) - 2)
    span = knots[k + 1] - knots[k]
    slope = np.where(span > 0, (speeds[k + 1] - speeds[k]) / np.where(span > 0, span, 1.0), 0.0)
    dt = t - knots[k]
    angle = cum[k] + speeds[k] * dt + 0.5 * slope * dt * dt
    return angle, slope


def unbalance_force(rotor, node: int, unbalance: float, speed_rpm: float | None, t: np.ndarray, phase: float = 0.0,
                    speed_profile=None) -> np.ndarray:
    """ROSS's force array (len(t), ndof) for an unbalance m e [kg m] at ``node``: at constant
    speed m e Ω² (cos(Ωt + φ), sin(Ωt + φ)), as ROSS's unbalance response defines it; with
    ``speed_profile`` [(t, rpm), ...] (``speed_rpm`` ignored) the run-up's force at the rotor
    angle θ = ∫Ω dt + φ, m e (Ω² cos θ + Ω̇ sin θ, Ω² sin θ − Ω̇ cos θ), as tiltpad's core
    applies it."""
    f = np.zeros((len(t), rotor.ndof))
    i = rotor.number_dof * node
    if speed_profile is None:
        w = speed_rpm * math.pi / 30.0
        f[:, i] = unbalance * w * w * np.cos(w * t + phase)
        f[:, i + 1] = unbalance * w * w * np.sin(w * t + phase)
        return f
    angle, wdot = rotor_angle(speed_profile, t)
    w = speed_at(speed_profile, t) * math.pi / 30.0
    th = angle + phase
    f[:, i] = unbalance * (w * w * np.cos(th) + wdot * np.sin(th))
    f[:, i + 1] = unbalance * (w * w * np.sin(th) - wdot * np.cos(th))
    return f


#: The lateral DOFs of a ROSS node (of its six: x, y, z, alpha, beta, theta) that tiltpad's
#: matrix rotor keeps, in its order.
_LATERAL = (0, 1, 3, 4)


def rotor(ross_rotor, speed_rpm: float = 0.0, load_angle_deg: float = -90.0) -> dict:
    """A ROSS ``Rotor`` as tiltpad's rotor of matrices (the matrix file of ``"rotor": {"kind":
    "matrices", "file": ...}``, docs/guide.md "Real rotors"), and the nodes of its bearings.

    Returns ``{"matrices": {"dofs": ["x", "y", "alpha", "beta"], "mass", "stiffness", "damping",
    "gyroscopic"}, "bearing_nodes": [...], "gravity": [g, 0]}``: the lateral DOFs of every node
    (ROSS's axial and torsional ones are uncoupled from them and left out), in tiltpad's frame
    (X along the static load at ``load_angle_deg`` in ROSS's x-y plane, −90 = −y, gravity as ROSS
    puts it; Y 90 deg ahead in the direction of rotation: see the module docs). The rotor's plain
    ``BearingElement`` s are left out (tiltpad bearings take their places: ``bearing_nodes``);
    every other element with coefficients (seals, ...) stays in K and C at ``speed_rpm``.
    ``gyroscopic`` is ROSS's G (per rad/s of spin). ``gravity`` is g along tiltpad's X, for the
    machine file's ``rotor.gravity`` when the static load is the weight along ``load_angle_deg``.
    """
    import ross as rs

    bearings = [b for b in ross_rotor.bearing_elements if type(b) is rs.BearingElement]
    others = [b for b in ross_rotor.bearing_elements if type(b) is not rs.BearingElement]
    bare = rs.Rotor(
        shaft_elements=ross_rotor.shaft_elements,
        disk_elements=ross_rotor.disk_elements,
        bearing_elements=others,
        point_mass_elements=ross_rotor.point_mass_elements,
    )
    per = bare.number_dof
    nodes = len(bare.nodes)
    if per != 6 or bare.ndof != 6 * nodes:
        raise ValueError(f"a ROSS rotor of six DOFs per node and no point masses (this one: {per} per node, "
                         f"{bare.ndof} in all for {nodes} nodes)")
    keep = [6 * k + d for k in range(nodes) for d in _LATERAL]
    w = float(speed_rpm) * math.pi / 30.0
    t2 = _frame(load_angle_deg)
    t = np.zeros((len(keep), len(keep)))
    for k in range(nodes):
        for off in (0, 2):  # (x, y) and (alpha, beta) turn alike
            i = 4 * k + off
            t[i:i + 2, i:i + 2] = t2

    def lateral(m):
        m = np.asarray(m, dtype=float)[np.ix_(keep, keep)]
        return (t @ m @ t.T).tolist()

    matrices = {
        "dofs": ["x", "y", "alpha", "beta"],
        "mass": lateral(bare.M(w)),
        "stiffness": lateral(bare.K(w)),
        "damping": lateral(bare.C(w)),
        "gyroscopic": lateral(bare.G()),
    }
    return {"matrices": matrices, "bearing_nodes": sorted(int(b.n) for b in bearings), "gravity": [9.80665, 0.0]}


def write_machine(directory, ross_rotor, bearings: Mapping[int, str], speed_rpm: float, name: str = "ROSS rotor",
                  **rotor_section) -> str:
    """Write ``directory/NAME-matrices.json`` and ``directory/NAME.json``, a machine file for
    ``tiltpad modes`` / ``simulate``: the rotor of :func:`rotor` (at ``speed_rpm``) under gravity
    on the bearing files ``bearings`` (node → path). ``rotor_section`` adds to the rotor section
    (``unbalance``, ``cross_coupling``, ...). Returns the machine file's path."""
    import json
    import os

    exported = rotor(ross_rotor, speed_rpm)
    stem = name.replace(" ", "-")
    matrices_path = os.path.join(directory, f"{stem}-matrices.json")
    with open(matrices_path, "w") as f:
        json.dump(exported["matrices"], f)
    section = {"kind": "matrices", "file": os.path.basename(matrices_path), "gravity": exported["gravity"]}
    section.update(rotor_section)
    machine = {
        "name": name,
        "rotor": section,
        "bearings": {str(n): os.path.abspath(p) for n, p in bearings.items()},
        "operating": {"speed_rpm": float(speed_rpm)},
    }
    path = os.path.join(directory, f"{stem}.json")
    with open(path, "w") as f:
        json.dump(machine, f, indent=1)
    return path


def bearing_loads(exported: dict) -> dict:
    """The static load [N] (tiltpad frame) on each bearing node of :func:`rotor`'s export under
    its gravity with the journals held at their centres: ``F_J − K_JO K_OO⁻¹ F_O`` (exact on two
    bearings, where a rigid-body motion of the supports loads nothing; what ``tiltpad modes``
    starts from on more)."""
    m = exported["matrices"]
    mass, k = np.array(m["mass"]), np.array(m["stiffness"])
    n = mass.shape[0]
    g = np.zeros(n)
    g[0::4] = exported["gravity"][0]
    g[1::4] = exported["gravity"][1]
    f = mass @ g
    j = [4 * b + a for b in exported["bearing_nodes"] for a in (0, 1)]
    o = [i for i in range(n) if i not in j]
    load = f[j] - k[np.ix_(j, o)] @ np.linalg.solve(k[np.ix_(o, o)], f[o])
    return {b: [float(load[2 * i]), float(load[2 * i + 1])] for i, b in enumerate(exported["bearing_nodes"])}

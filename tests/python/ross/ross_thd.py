#!/usr/bin/env python
"""Run ROSS's thermo-hydrodynamic tilting-pad journal bearing model (ross.TiltingPad,
ross-rotordynamics 2.3.0) on a JSON case and print ONE JSON object with the results.

Usage:
    python tests/python/ross/ross_thd.py CASE.json [--speeds 1000,2000] [--nx 30] [--nz 30]
                                               [--thermal full|adiabatic] [--equilibrium determine|match]

Everything ROSS prints (REFPROP noise at import, its own "WARNING:" lines) goes to stderr; the
WARNING lines are also collected into the JSON ("ross_warnings").

CASE.json (tiltpad's bearing JSON is accepted as is; extra keys add the thermal data)
---------------------------------------------------------------------------------------
  journal_diameter  m
  length            m, pad axial length
  pad_clearance     m, MACHINED pad clearance Cp (or "bearing_clearance": Cb)
  pads              {count, arc_deg, pivot_offset, preload, first_pivot_deg}
                    or "pivot_deg": [..] instead of first_pivot_deg.
                    Pivot angles in tiltpad's convention: from the LOAD direction, positive
                    in the direction of rotation.
  pad_thickness     m (pivot at radius R + Cp + t in both codes)
  lubricant         "ISOVG32" | "ISOVG46" | "ISOVG68" (ROSS's table), or
                    {"viscosity_ref": Pa s, "T_ref_C": 40, "beta": 1/K,
                     "density", "specific_heat", "thermal_conductivity"}  (mu = mu_ref exp(-beta (T-T_ref))), or
                    {"viscosity": Pa s, "density"} (tiltpad's isoviscous form: ROSS still runs its
                     energy equation, with constant viscosity), or a raw ROSS dict (liquid_viscosity1 ...).
  thermal           {"supply_temperature_C": 40, "lubricant": <overrides lubricant>,
                     "thermal_type": "full"|"adiabatic", "hot_oil_carry_over": 0.8,
                     "k_pad": 116, "h_sump": 1.42, "h_edge": 1500}      (all optional; ROSS defaults shown)
  operating         {"speed_rpm": number or list, "load": N (magnitude along the load direction)}
  grid              {"circumferential": nx, "axial": nz, "radial_pad": nr_pad}
  ross              optional overrides: {"equilibrium": "determine"|"match", "eccentricity": e/Cb,
                     "attitude_from_load_deg": ..., "pad_angles": [...rad], "solver_options": {...},
                     "continuation": true}

CONVERSIONS (read from the installed ross/bearings/tilting_pad.py and ross/units.py)
----------------------------------------------------------------------------------
* Clearance: ROSS's `radial_clearance` is the ASSEMBLED (bearing) clearance Cb: ROSS sets the pad
  radius Rp = R + radial_clearance/(1 - preload), and its film is h = radial_clearance at the pivot
  with the journal centred. So radial_clearance = Cb = Cp (1 - m). ROSS's eccentricity ratio is
  e/Cb; this script also prints e/Cp. ROSS uses preload[0], pad_arc[0], offset[0] and
  pad_axial_length[0] for all pads.
* Units: ROSS's @check_units converts pint Quantities, and takes PLAIN numbers in its base units:
  angles in rad (pivot_angle, pad_arc, attitude_angle), temperature in K (oil_supply_temperature),
  frequency in rad/s -- NOT the degrees / degC / rpm its docstring says. This script always passes
  Q_(.., "deg"), Q_(.., "degC"), Q_(.., "RPM"). Internally ROSS works in rad, rad/s and degC
  (the oil supply temperature is converted K -> degC), and all its temperature outputs are degC.
  journal_temperature is NOT passed (a Quantity would be converted to K and then used as degC).
* Angles: ROSS's frame is (x, y) with angles measured from +x towards +y, and the journal turns
  from +x towards +y (the Couette term and the oil inlet at the pad's low-angle edge show
  this). The load is given as the force applied to the journal, load=[Fx, Fy]. This script
  puts the load along -y (ROSS angle 270 deg, as ROSS's own example) so:
      ROSS angle = 270 deg + (tiltpad angle from the load direction, in the direction of rotation)
  e.g. tiltpad pivots 36 + 72 k  ->  ROSS 306, 18, 90, 162, 234 deg (load between pads 5 and 1).
  Attitude: ROSS's attitude_angle is the ANGLE OF THE JOURNAL CENTRE POSITION in its frame;
  "attitude_from_load_deg" = ROSS attitude - 270 (positive = displaced in the direction of rotation).
* Coefficients: ROSS's K = -dF/dq, C = -dF/dqdot, synchronously reduced over pad tilt
  (Sw = Aj - Hj Bj^-1 Vj at the running speed). NOTE: ROSS 2.3.0 reports kxy = 2 Re(Sw[0,1]) and
  kyx = 2 Re(Sw[1,0]) (a factor 2 in its code) but cxy = Im(Sw[0,1])/w. Both the as-reported
  values and the values straight from Sw are printed. Mapping to tiltpad's frame
  (X along the load = ROSS -y, Y 90 deg ahead in rotation = ROSS +x):
      K_XX = k_yy, K_YY = k_xx, K_XY = -k_yx, K_YX = -k_xy   (same for C).
  Dimensionless with Cp as tiltpad does: Kbar = K Cp / W, Bbar = B Cp Omega / W.
* Power loss is NOT an output of ROSS 2.3.0; this script post-processes ROSS's final fields:
  P = sum_pads int (mu U/h + (h/2) dp/dx) U dA with U = Omega R, mu = a exp(b T) (laminar, the
  film temperature field, full film everywhere, pads only, no groove churning).
"""

import argparse
import contextlib
import io
import json
import sys
import time
import warnings

import os

import numpy as np

# CoolProp (imported by ROSS) writes REFPROP noise straight to file descriptor 1: point fd 1 at
# stderr for the whole run and keep the real stdout for the one JSON object.
sys.stdout.flush()
_REAL_STDOUT = os.fdopen(os.dup(1), "w")
os.dup2(2, 1)

import ross  # noqa: E402
from ross.bearings.tilting_pad import TiltingPad  # noqa: E402
from ross.bearings.lubricants import lubricants_dict  # noqa: E402
from ross.units import Q_  # noqa: E402

import ross.bearings.tilting_pad as _tp  # noqa: E402

LOAD_ANGLE_ROSS_DEG = 270.0  # load along -y in ROSS's frame

# Record what ROSS's Nelder-Mead (scipy fmin, whose result flags ROSS throws away) did.
_FMIN_LOG = []
_orig_fmin = _tp.fmin


POLISH = {"enabled": True, "max_iter": 8}


_STATE_ATTRS = ("temperature_init", "T_inlet", "T_outlet", "Q_inlet", "Q_outlet", "T_pad",
                "T_pad_surface", "h_film_pad", "mu_turb", "reynolds_field", "pressure", "h",
                "dp_dx", "dp_dz")
PENALTY = 1e12


def _guarded(func):
    """ROSS's objectives keep their temperature fields between calls; one call that puts the
    journal into a pad (h <= 0) leaves NaN/inf fields (or raises ZeroDivisionError) and every
    later call is NaN. Restore the fields of the last good call and return a penalty instead."""
    owner = getattr(func, "__self__", None)
    stats = {"rejected": 0}

    def wrapped(x, *a):
        snap = {n: np.array(getattr(owner, n), copy=True) for n in _STATE_ATTRS
                if owner is not None and getattr(owner, n, None) is not None}
        try:
            with np.errstate(all="ignore"), warnings.catch_warnings():
                warnings.simplefilter("ignore")
                val = func(x, *a)
            bad = not np.isfinite(val) or any(
                not np.all(np.isfinite(getattr(owner, n))) for n in ("temperature_init", "pressure")
                if owner is not None)
        except (ZeroDivisionError, FloatingPointError, ValueError, np.linalg.LinAlgError):
            bad = True
        if bad:
            stats["rejected"] += 1
            for n, v in snap.items():
                setattr(owner, n, v)
            return PENALTY
        return val

    return wrapped, stats


def _residual(b, x):
    """ROSS's own determine_eccentricity objective, as the vector it takes the norm of:
    [sum Fx + load_x, sum Fy + load_y] in N and the pad moments about the pivots in N m
    (non-finite -> inf, with the fields of the last good call restored)."""
    g, _ = _guarded(b._equilibrium_objective)
    if g(np.asarray(x, dtype=float)) >= PENALTY:
        return np.full(b.n_pad + 2, np.inf)
    return np.r_[np.sum(b.force_x_dim) + b.fxs_load, np.sum(b.force_y_dim) + b.fys_load,
                 b.moment_j_dim]


def _polish(b, x0):
    """Finish ROSS's Nelder-Mead result with Newton steps on ROSS's own residual vector.

    ROSS's objective is noisy at the 0.2-1 % level in the forces (each call starts from the
    previous call's temperature fields and carry-over inlet temperatures) while the pad moments
    are smooth, and Nelder-Mead on the norm of [forces (N), moments (N m)] stalls with the
    loaded pads' moments unbalanced. So: inner loop = per-pad Newton on the pad tilts for zero
    moment (diagonal derivative from one all-pads perturbation), outer loop = 2-D Newton on
    (eccentricity, attitude) for zero force residual, with steps large against the noise."""
    W = float(np.hypot(b.fxs_load, b.fys_load))
    arm = b.pad_radius + b.pad_thickness
    n = b.n_pad
    stats = {"evaluations": 0}

    def res(x):
        stats["evaluations"] += 1
        return _residual(b, x)

    def balance_pads(x, r):
        x = x.copy()
        for _ in range(8):
            if np.all(np.abs(r[2:]) < 1e-4 * W * arm):
                break
            d = np.maximum(2e-6, 0.01 * np.abs(x[2:]))
            xp = x.copy()
            xp[2:] += d
            rp = res(xp)
            if not np.all(np.isfinite(rp)):
                xp[2:] = x[2:] - d
                rp = res(xp)
                d = -d
            dm = (rp[2:] - r[2:]) / d
            step = np.where(np.abs(dm) > 0, -r[2:] / np.where(dm == 0, 1, dm), 0.0)
            step = np.clip(step, -0.3 * np.abs(x[2:]) - 5e-5, 0.3 * np.abs(x[2:]) + 5e-5)
            xn = x.copy()
            xn[2:] += step
            rn = res(xn)
            if not np.all(np.isfinite(rn)):
                xn[2:] = x[2:] + 0.3 * step
                rn = res(xn)
                if not np.all(np.isfinite(rn)):
                    break
            x, r = xn, rn
        return x, r

    x = np.array(x0, dtype=float)
    res(x)  # let the thermal state settle at the start point
    r = res(x)
    log = dict(start_force_N=[float(v) for v in r[:2]], start_moments_Nm=[float(v) for v in r[2:]])
    x, r = balance_pads(x, r)
    best = (np.linalg.norm(r[:2]), x.copy(), r.copy())
    outer = 0
    for outer in range(POLISH["max_iter"]):
        if np.max(np.abs(r[:2])) < 2e-3 * W:
            break
        J = np.zeros((2, 2))
        for j, h in ((0, 5e-3), (1, 5e-3)):
            xp = x.copy()
            xp[j] += h
            rp = res(xp)
            xp, rp = balance_pads(xp, rp)
            J[:, j] = (rp[:2] - r[:2]) / h
        dx = np.linalg.solve(J, -r[:2])
        dx *= min(1.0, 0.1 / max(abs(dx[0]), 1e-12), 0.1 / max(abs(dx[1]), 1e-12))
        xn = x.copy()
        xn[:2] += dx
        rn = res(xn)
        if not np.all(np.isfinite(rn)):
            xn[:2] = x[:2] + 0.3 * dx
            rn = res(xn)
        xn, rn = balance_pads(xn, rn)
        if not np.all(np.isfinite(rn)):
            break
        x, r = xn, rn
        if np.linalg.norm(r[:2]) < best[0]:
            best = (np.linalg.norm(r[:2]), x.copy(), r.copy())
    _, x, r = best
    log.update(outer_iterations=outer + 1, evaluations=stats["evaluations"],
               end_force_N=[float(v) for v in r[:2]], end_moments_Nm=[float(v) for v in r[2:]])
    return x, log


def _logged_fmin(func, x0, *a, **k):
    k = dict(k)
    want_full = k.get("full_output", False)
    k["full_output"] = True
    x0 = np.atleast_1d(np.asarray(x0, dtype=float))
    is_journal = getattr(func, "__name__", "") == "_equilibrium_objective"
    if is_journal:
        # scipy's default first simplex moves each variable by 5 %: 0.24 rad (14 deg) of attitude
        # near 270 deg, which pushes a heavily loaded journal into a pad. Use small steps instead.
        steps = np.r_[0.02, 0.02, np.maximum(0.05 * np.abs(x0[2:]), 2e-5)]
        k["initial_simplex"] = np.vstack([x0] + [x0 + np.eye(x0.size)[j] * steps[j] for j in range(x0.size)])
    gfunc, stats = _guarded(func)
    xopt, fopt, n_iter, n_fev, flag = _orig_fmin(gfunc, x0, *a, **k)[:5]
    entry = dict(n_var=int(np.size(x0)), fopt=float(fopt), iterations=int(n_iter),
                 evaluations=int(n_fev), rejected_nonfinite=stats["rejected"],
                 warnflag={0: "converged", 1: "maxfun reached", 2: "maxiter reached"}.get(flag, flag))
    owner = getattr(func, "__self__", None)
    if (POLISH["enabled"] and owner is not None and getattr(func, "__name__", "") == "_equilibrium_objective"):
        xopt, entry["polish"] = _polish(owner, xopt)
        fopt = func(xopt)
    _FMIN_LOG.append(entry)
    return (xopt, fopt, n_iter, n_fev, flag) if want_full else xopt


_tp.fmin = _logged_fmin
_ORIG_TURB = _tp._calculate_turbulent_viscosity_numba


def use_laminar_energy_equation():
    """Sensitivity switch: replace ROSS's eddy-viscosity function by a laminar one before numba
    compiles the energy-equation assembly that calls it (a numba global is bound at compile time)."""
    from numba import njit

    @njit
    def _laminar(h_p_loc, mi_p, dp_dx, dp_dz, speed, rho, mu_0, radial_clearance, journal_radius,
                 pad_axial_length):
        re = rho * speed * journal_radius * (h_p_loc / pad_axial_length) * radial_clearance / (mu_0 * mi_p)
        return mi_p, re

    _tp._calculate_turbulent_viscosity_numba = _laminar


class _TeeWarnings(io.TextIOBase):
    """Send ROSS's prints to stderr and keep its WARNING lines."""

    def __init__(self):
        self.lines = []
        self._partial = ""

    def write(self, s):
        sys.stderr.write(s)
        self._partial += s
        while "\n" in self._partial:
            line, self._partial = self._partial.split("\n", 1)
            if "WARNING" in line.upper():
                self.lines.append(line.strip())
        return len(s)


def lubricant_dict(spec):
    if isinstance(spec, str):
        if spec not in lubricants_dict:
            raise SystemExit(f"unknown ROSS lubricant {spec!r}; have {list(lubricants_dict)}")
        return spec, dict(lubricants_dict[spec])
    if "liquid_viscosity1" in spec:
        return "custom (raw ROSS dict)", dict(spec)
    base = {
        "vapour_viscosity": 9e-06, "vapour_density": 0.029, "vapour_specific_heat": 1000.0,
        "vapour_thermal_conductivity": 0.026, "saturation_pressure": 1e5, "surface_tension": 0.04,
        "molecular_weight": 0.5,
    }
    if "viscosity_ref" in spec:
        t_ref = spec.get("T_ref_C", 40.0)
        mu1 = spec["viscosity_ref"]
        mu2 = mu1 * np.exp(-spec["beta"] * 60.0)
        kind = f"exponential mu = {mu1} exp(-{spec['beta']} (T - {t_ref}))"
    elif "viscosity" in spec:
        t_ref = 40.0
        mu1 = mu2 = spec["viscosity"]
        kind = f"isoviscous {mu1} Pa s"
    else:
        raise SystemExit("lubricant needs viscosity_ref+beta, viscosity, or a ROSS name")
    base.update(
        liquid_viscosity1=mu1, temperature1=t_ref + 273.15,
        liquid_viscosity2=mu2, temperature2=t_ref + 60.0 + 273.15,
        liquid_density=spec.get("density", 860.0),
        liquid_specific_heat=spec.get("specific_heat", 1951.0),
        liquid_thermal_conductivity=spec.get("thermal_conductivity", 0.13),
    )
    return kind, base


def build(case, args):
    pads = case["pads"]
    n_pad = int(pads["count"])
    arc = float(pads["arc_deg"])
    preload = float(pads.get("preload", 0.0))
    offset = float(pads.get("pivot_offset", 0.5))
    if "pivot_deg" in pads:
        piv_tp = [float(a) for a in pads["pivot_deg"]]
    else:
        piv_tp = [float(pads["first_pivot_deg"]) + 360.0 / n_pad * k for k in range(n_pad)]
    piv_ross = [(LOAD_ANGLE_ROSS_DEG + a) % 360.0 for a in piv_tp]
    if "pad_clearance" in case:
        cp = float(case["pad_clearance"])
        cb = cp * (1.0 - preload)
    else:
        cb = float(case["bearing_clearance"])
        cp = cb / (1.0 - preload)
    thermal = case.get("thermal", {})
    lub_name, lub = lubricant_dict(thermal.get("lubricant", case.get("lubricant", "ISOVG32")))
    grid = case.get("grid", {})
    nx = args.nx or int(grid.get("circumferential", 30))
    nz = args.nz or int(grid.get("axial", 30))
    nr = int(grid.get("radial_pad", 15))
    supply = float(thermal.get("supply_temperature_C", 40.0))
    kw = dict(
        n=0,
        journal_diameter=float(case["journal_diameter"]),
        radial_clearance=cb,
        pad_thickness=float(case.get("pad_thickness", 0.0)),
        pivot_angle=Q_(piv_ross, "deg"),
        pad_arc=Q_([arc] * n_pad, "deg"),
        pad_axial_length=[float(case["length"])] * n_pad,
        pre_load=[preload] * n_pad,
        offset=[offset] * n_pad,
        lubricant=lub,
        oil_supply_temperature=Q_(supply, "degC"),
        nx=nx, nz=nz, nr_pad=nr,
        thermal_type=args.thermal or thermal.get("thermal_type", "full"),
    )
    for key in ("hot_oil_carry_over", "k_pad", "h_sump", "h_edge", "max_inlet_iterations",
                "inlet_temperature_tolerance", "max_jtemp_iter", "jtemp_error"):
        if key in thermal:
            kw[key] = thermal[key]
    geo = dict(n_pad=n_pad, arc_deg=arc, preload=preload, offset=offset, cp=cp, cb=cb,
               pivots_tiltpad_deg=piv_tp, pivots_ross_deg=piv_ross, lubricant=lub_name,
               lubricant_props=lub, supply_C=supply, nx=nx, nz=nz, nr_pad=nr)
    return kw, geo


class _NoCoefficients(TiltingPad):
    """Pre-run helper: ROSS's match_eccentricity pad equilibrium without the coefficient step."""

    def coefficients(self):
        for name in ("kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy"):
            setattr(self, name, 0.0)


def pad_forces_from_fields(b, pressure_dim):
    """Integrate ROSS's final dimensional pressure fields the way ROSS does (radial force
    along the tilted pivot line)."""
    fx = np.zeros(b.n_pad)
    fy = np.zeros(b.n_pad)
    for k in range(b.n_pad):
        p = pressure_dim[:, :, k]
        f1 = -np.trapezoid(np.trapezoid(p * np.cos(b.xtheta)[None, :], b.xtheta, axis=1), b.xz)
        f1 *= b.pad_radius * b.pad_axial_length
        ang = b.psi_pad[k] + b.pivot_angle[k]
        fx[k] = f1 * np.cos(ang)
        fy[k] = f1 * np.sin(ang)
    return fx, fy


def power_loss(b, pressure_dim, temperature):
    omega = b.speed
    R = b.journal_radius
    U = omega * R
    L = b.pad_axial_length
    total = 0.0
    per_pad = []
    for k in range(b.n_pad):
        h = b.h_dim[:, :, k]
        mu = b.a_a * np.exp(b.b_b * temperature[:, :, k])
        p = pressure_dim[:, :, k]
        dx = b.dtheta * R
        # pressure gradient with p = 0 on the pad's leading/trailing edges (half a cell outside)
        pp = np.concatenate([np.zeros((p.shape[0], 1)), p, np.zeros((p.shape[0], 1))], axis=1)
        dpdx = (pp[:, 2:] - pp[:, :-2]) / (2 * dx)
        dpdx[:, 0] = (pp[:, 2] - pp[:, 0]) / (1.5 * dx)
        dpdx[:, -1] = (pp[:, -1] - pp[:, -3]) / (1.5 * dx)
        tau = mu * U / h + 0.5 * h * dpdx
        dA = dx * L * b.dz  # dz is the dimensionless axial step (z in [-0.5, 0.5])
        pk = float(np.sum(tau * U) * dA)
        per_pad.append(pk)
        total += pk
    return total, per_pad


def _turbulence_diag(b, k, T):
    """ROSS's eddy-viscosity factor mu_t/mu on the final fields of pad k (its energy equation
    uses mu_t; its Reynolds equation uses laminar mu), ROSS's local 'Reynolds number'
    rho*omega*R*h*C/(mu*L) (which has units 1/m: it is the true rho*U*h/mu divided by L [m]),
    and the true film Reynolds number rho*U*h/mu."""
    p_nd = b.pressure_nd[:, :, k]
    h_nd = b.h_0[:, :, k]
    mi = b.a_a * np.exp(b.b_b * T) / b.mu_0
    dpx, dpz = _tp._calculate_pressure_gradients_numba(p_nd, b.nx, b.nz, b.dx, b.dz)
    ratio = np.ones_like(mi)
    re_ross = np.zeros_like(mi)
    for i in range(b.nz):
        for j in range(b.nx):
            mt, re = _ORIG_TURB(h_nd[i, j], mi[i, j], dpx[i, j], dpz[i, j], b.speed, b.rho, b.mu_0,
                                b.radial_clearance, b.journal_radius, b.pad_axial_length)
            ratio[i, j] = mt / mi[i, j]
            re_ross[i, j] = re
    re_true = b.rho * b.speed * b.journal_radius * h_nd * b.radial_clearance / (b.mu_0 * mi)
    return dict(reynolds_ross_max=float(re_ross.max()), reynolds_true_max=float(re_true.max()),
                eddy_factor_energy_eq_max=float(ratio.max()),
                eddy_factor_energy_eq_mean=float(ratio.mean()))


def run_speed(kw, geo, rpm, load, init, eq_type, solver_options):
    ross_out = _TeeWarnings()
    _FMIN_LOG.clear()
    t0 = time.time()
    pre_time = 0.0
    with contextlib.redirect_stdout(ross_out), warnings.catch_warnings(record=True) as wlist:
        warnings.simplefilter("always")
        att0 = Q_(LOAD_ANGLE_ROSS_DEG + init["attitude_from_load_deg"], "deg")
        pad_angles = init.get("pad_angles")
        common = dict(kw, frequency=Q_([rpm], "RPM"), load=[0.0, -load],
                      eccentricity=init["eccentricity"], attitude_angle=att0)
        if eq_type == "determine_eccentricity" and pad_angles is None:
            # pad tilts at the guessed journal position, from ROSS's own per-pad moment balance
            pre = _NoCoefficients(**dict(common, equilibrium_type="match_eccentricity"))
            pad_angles = list(pre.psi_pad)
            pre_time = time.time() - t0
        extra = {}
        if eq_type == "determine_eccentricity":
            extra = dict(initial_pads_angles=pad_angles, solver_options=solver_options)
        b = TiltingPad(**dict(common, equilibrium_type=eq_type, **extra))
    wall = time.time() - t0
    fmin_log = list(_FMIN_LOG)
    if eq_type == "determine_eccentricity":
        fmin_main = fmin_log[-1]
    else:
        fmin_main = dict(pads=fmin_log[-b.n_pad:])
    pressure = b.pressure_fields[-1]
    temperature = b.temperature_fields[-1]
    fx_fields, fy_fields = pad_forces_from_fields(b, pressure)
    p_loss, p_pad = power_loss(b, pressure, temperature)
    n_pad = b.n_pad
    e = float(b.eccentricity)
    att = float(np.degrees(b.attitude_angle)) % 360.0
    Sw = b.Sw
    kr = np.real(Sw)
    cr = np.imag(Sw) / b.speed
    rep = {n: float(np.atleast_1d(getattr(b, n))[0]) for n in
           ("kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy")}
    sw = dict(kxx=kr[0, 0], kxy=kr[0, 1], kyx=kr[1, 0], kyy=kr[1, 1],
              cxx=cr[0, 0], cxy=cr[0, 1], cyx=cr[1, 0], cyy=cr[1, 1])
    sw = {k: float(v) for k, v in sw.items()}
    tp = {"KXX": sw["kyy"], "KXY": -sw["kyx"], "KYX": -sw["kxy"], "KYY": sw["kxx"],
          "BXX": sw["cyy"], "BXY": -sw["cyx"], "BYX": -sw["cxy"], "BYY": sw["cxx"]}
    omega = b.speed
    cp = geo["cp"]
    tp_bar = {k: (v * cp / load if k[0] == "K" else v * cp * omega / load) for k, v in tp.items()}
    pads = []
    for k in range(n_pad):
        T = temperature[:, :, k]
        entry = dict(
            pivot_ross_deg=geo["pivots_ross_deg"][k],
            pivot_from_load_deg=geo["pivots_tiltpad_deg"][k],
            tilt_rad=float(b.psi_pad[k]),
            film_T_max_C=float(T.max()),
            film_T_mean_C=float(T.mean()),
            T_inlet_C=float(b.T_inlet[k]),
            T_outlet_C=float(b.T_outlet[k]),
            p_max_Pa=float(pressure[:, :, k].max()),
            h_min_m=float(b.h_dim[:, :, k].min()),
            h_pivot_m=float(b.h_pivot[k]),
            force_x_N=float(fx_fields[k]),
            force_y_N=float(fy_fields[k]),
            power_loss_W=p_pad[k],
            **_turbulence_diag(b, k, T),
        )
        if b.T_pad is not None and kw.get("thermal_type", "full") == "full":
            entry["pad_surface_T_max_C"] = float(b.T_pad[k, :, 0].max())
            entry["pad_body_T_max_C"] = float(b.T_pad[k].max())
        pads.append(entry)
    fxo = float(b.force_x_total_list[-1])
    fyo = float(b.force_y_total_list[-1])
    hist = b.optimization_history.get(0, [])
    res = dict(
        speed_rpm=rpm,
        load_N=load,
        equilibrium_type=eq_type,
        wall_time_s=round(wall, 2),
        prerun_time_s=round(pre_time, 2),
        objective_evaluations=len(hist),
        final_objective=float(hist[-1]) if hist else None,
        eccentricity_over_Cb=e,
        eccentricity_over_Cp=e * geo["cb"] / cp,
        attitude_ross_deg=att,
        attitude_from_load_deg=(att - LOAD_ANGLE_ROSS_DEG + 180.0) % 360.0 - 180.0,
        journal_x_m=e * geo["cb"] * np.cos(b.attitude_angle),
        journal_y_m=e * geo["cb"] * np.sin(b.attitude_angle),
        force_residual_at_equilibrium_N=[fxo + 0.0, fyo - load],
        force_residual_final_fields_N=[float(fx_fields.sum()), float(fy_fields.sum() - load)],
        film_T_max_C=float(temperature.max()),
        ross_maxT_C=float(b.maxT_list[-1]),
        ross_maxP_Pa=float(b.maxP_list[-1]),
        h_min_m=float(b.h_dim.min()),
        journal_T_C=float(b._compute_journal_temperature()),
        power_loss_W=p_loss,
        pads=pads,
        K_reported=rep,
        K_from_Sw=sw,
        tiltpad_frame=tp,
        tiltpad_frame_dimensionless_Cp=tp_bar,
        ross_warnings=ross_out.lines + [str(w.message).splitlines()[0] for w in wlist],
    )
    # Residual of the REPORTED state: one more pass of ROSS's own objective at the final
    # position/tilts, starting from the final (carry-over) temperature fields.
    with contextlib.redirect_stdout(ross_out):
        score = b._equilibrium_objective(np.array(b.xdin, dtype=float))
    res["recheck_objective"] = float(score)
    res["recheck_force_residual_N"] = [float(np.sum(b.force_x_dim)), float(np.sum(b.force_y_dim) - load)]
    res["recheck_pad_moments_Nm"] = [float(m) for m in b.moment_j_dim]
    res["nelder_mead"] = fmin_main
    if "pad_surface_T_max_C" in pads[0]:
        res["pad_surface_T_max_C"] = max(p["pad_surface_T_max_C"] for p in pads)
    state = dict(eccentricity=e, attitude_from_load_deg=res["attitude_from_load_deg"],
                 pad_angles=[float(a) for a in b.psi_pad])
    return res, state


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("case")
    ap.add_argument("--speeds", help="comma-separated rpm list, overrides operating.speed_rpm")
    ap.add_argument("--nx", type=int)
    ap.add_argument("--nz", type=int)
    ap.add_argument("--thermal", choices=["full", "adiabatic"])
    ap.add_argument("--equilibrium", choices=["determine", "match"])
    ap.add_argument("--laminar-energy", action="store_true",
                    help="sensitivity: switch off ROSS's eddy viscosity in its energy equation")
    ap.add_argument("--no-polish", action="store_true",
                    help="keep ROSS's bare Nelder-Mead result (no Newton polish of the pad moments)")
    args = ap.parse_args()
    with open(args.case) as f:
        case = json.load(f)
    POLISH["enabled"] = not args.no_polish
    if args.laminar_energy:
        use_laminar_energy_equation()
    kw, geo = build(case, args)
    op = case["operating"]
    speeds = args.speeds and [float(s) for s in args.speeds.split(",")] or op["speed_rpm"]
    speeds = [float(s) for s in np.atleast_1d(speeds)]
    load = float(op["load"])
    rcfg = case.get("ross", {})
    eq = args.equilibrium or rcfg.get("equilibrium", "determine")
    eq_type = {"determine": "determine_eccentricity", "match": "match_eccentricity"}[eq]
    solver = rcfg.get("solver_options", {"xtol": 1e-4, "ftol": 2e-3 * load, "maxiter": 1500})
    init = dict(eccentricity=rcfg.get("eccentricity", 0.5),
                attitude_from_load_deg=rcfg.get("attitude_from_load_deg", 0.0),
                pad_angles=rcfg.get("pad_angles"))
    out = dict(
        tool="ross_thd.py", ross_version=ross.__version__, case=case.get("name", args.case),
        input=args.case,
        geometry=dict(
            journal_diameter=kw["journal_diameter"], length=kw["pad_axial_length"][0],
            pad_clearance_Cp=geo["cp"], bearing_clearance_Cb=geo["cb"],
            n_pad=geo["n_pad"], arc_deg=geo["arc_deg"], offset=geo["offset"],
            preload=geo["preload"], pad_thickness=kw["pad_thickness"],
            pivots_from_load_deg=geo["pivots_tiltpad_deg"], pivots_ross_deg=geo["pivots_ross_deg"],
            load_direction_ross_deg=LOAD_ANGLE_ROSS_DEG),
        lubricant=dict(name=geo["lubricant"], **{k: geo["lubricant_props"][k] for k in (
            "liquid_viscosity1", "temperature1", "liquid_viscosity2", "temperature2",
            "liquid_density", "liquid_specific_heat", "liquid_thermal_conductivity")}),
        supply_temperature_C=geo["supply_C"],
        model=dict(thermal_type=kw["thermal_type"], nx=geo["nx"], nz=geo["nz"], nr_pad=geo["nr_pad"],
                   equilibrium_type=eq_type, solver_options=solver, newton_polish=POLISH["enabled"],
                   energy_equation_eddy_viscosity=not args.laminar_energy,
                   overrides={k: kw[k] for k in ("hot_oil_carry_over", "k_pad", "h_sump", "h_edge")
                              if k in kw}),
        results=[],
    )
    t_all = time.time()
    for rpm in speeds:
        res, state = run_speed(kw, geo, rpm, load, init, eq_type, solver)
        out["results"].append(res)
        if rcfg.get("continuation", True) and eq_type == "determine_eccentricity":
            init = state
        print(f"[ross_thd] {rpm:.0f} rpm done in {res['wall_time_s']} s: e/Cb={res['eccentricity_over_Cb']:.4f} "
              f"Tmax={res['film_T_max_C']:.2f} C", file=sys.stderr)
    out["total_wall_time_s"] = round(time.time() - t_all, 2)
    _REAL_STDOUT.write(json.dumps(out, indent=1, default=float) + "\n")
    _REAL_STDOUT.flush()


if __name__ == "__main__":
    main()

"""Someya (1989) Calculation No. 32 with flooded side pads: an independent full-film reference for B̄yy.

The source of the "full-film solver" B̄yy in tests/unloaded_pads.rs
(`flooded_pads_damp_as_full_films_on_someyas_load_on_pad_bearing`), written from the conventions
of /work/shared/PHYSICS.md without tiltpad's code.

Run (about 5.5 minutes on 2 cores; numpy and scipy):
    python tests/python/someya_full_film.py            # three grids, Richardson, the table below
    python tests/python/someya_full_film.py --check    # CI (python/ci.sh): the 40 x 20 grid only (~10 s);
        # exit 1 if its B̄yy differs by more than 0.5 % from the values in tests/unloaded_pads.rs
        # (read from the test's `rows`), which are this script's converged values.

Bearing: four pads of 80°, load on pad (pivots at 0°, 90°, 180°, 270° from the load +X, pad 0
under the load), centred pivots, L/D = 1, zero preload (Cb = Cp), laminar, isoviscous, rigid pivots,
massless pads. Dimensionless throughout, so D, Cp, μ and the speed drop out.

Model
- Per pad, the isoviscous finite-length Reynolds equation in θ, Z = z/R, H = h/Cp,
  P = p Cp²/(μ Ω R²), τ = Ω t:  ∂θ(H³ ∂θP) + ∂Z(H³ ∂ZP) = 6 ∂θH + 12 ∂τH,  P = 0 on the pad's
  edges and axial ends; H = 1 − X cos θ − Y sin θ − D̄ sin(θ − θp), D̄ = Rpiv δ / Cp (so Rpiv drops
  out of massless pads); ∂τH from the rates of X, Y, D̄.
- Loads (PHYSICS.md): Fx = −∫∫P cos θ, Fy = −∫∫P sin θ, M/Rpiv = −∫∫P sin(θ − θp), dθ dZ, in units
  μ Ω R² (R/Cp)².
- Pad 0 (under the load): Swift–Stieber (Reynolds) cavitation, P ≥ 0 as a complementarity problem
  on the discrete equations, also in every perturbation (it is re-solved, not clipped).
- Equilibrium: y = 0 (a centred pivot's film force passes through the pivot, so pad 0 pushes
  along X; the printed Fy/W and M/W check it); pad 0's tilt gives M = 0 (Brent on D̄ inside the
  loaded range, between the all-diverging film and contact) and X gives Fx = −W̄ (Brent), with
  W̄ = W / (μ Ω R² (R/Cp)²) = (L/R) / (π S) from S = μ N L D (R/Cp)² / W, N = Ω/2π (tiltpad's
  Cp-based Sommerfeld number, `Bearing::load_for_sommerfeld`). ε = e/Cp = X.
- Pads 1 and 3 (90°, 270°): the journal moves across their pivot lines, their tilt D̄ = X sin θp
  makes H ≡ 1, P ≡ 0: flooded. Their perturbations are solved as full films (no cavitation).
- Pad 2 (top): the journal retreats from it (e_r = −X < 0); with a centred pivot it carries
  nothing at any tilt that keeps its film diverging, and no tilt up to contact balances a loaded
  film (its moment is ≤ 0 at every tilt; checked): zero coefficients, left out (as in tiltpad,
  whose test expects flooded = [false, true, false, true], the top pad unloaded).
- Pad coefficients (3 × 3 in X, Y, D̄): K_ab = −∂F_a/∂q_b, B_ab = −∂F_a/∂q̇_b by central finite
  differences of the nonlinear solutions, step 1e-6 (Cp, Cp Ω) (steps 1e-4 … 1e-7 agree to 2e-7).
- Synchronous reduction (whirl = spin, massless pads): Z = K + i B per pad,
  Z_eff = Z_jj − Z_jδ Z_δj / Z_δδ, summed over pads 0, 1, 3; K̄ = Re Z / W̄, B̄ = Im Z / W̄
  (= K Cp / W and B Cp Ω / W, tiltpad's `stiffness_dimensionless`, `damping_dimensionless`).

Discretisation: per pad a uniform vertex grid of n intervals over the arc and m over the half
length (mirror symmetry at the mid-plane, ghost node), conservative five-point stencil with H³ at
the θ mid-points (exact H), the wedge term as the difference of H between mid-points, the
squeeze term at the node; trapezoidal load integrals. The discrete complementarity problem is
solved exactly by the primal-dual active-set method (sparse LU, scipy's SuperLU, on the free
nodes; warm-started from the previous set; a projected-SOR start if the set cycles). Grids
(n, m) = (40, 20), (80, 40), (160, 80) (tiltpad's test: 60 × 30 over the full length), Richardson
extrapolation from the three with the observed order.

Independence from tiltpad: same equations and conventions (PHYSICS.md, by design, so that the
definitions match), none of its code or algorithms: tiltpad uses its own grid with an axial
discrete-sine-mode solution, a capacitance / free-set / banded complementarity solver, a
linearised perturbation on the static cavitated set, a Newton equilibrium with a KC Jacobian
and its own reduction; this script uses sparse direct solves on a vertex grid, a primal-dual
active-set method, finite differences of re-solved nonlinear films, nested Brent equilibria and
a 3 × 3 complex condensation. A shared modelling choice (the flooded side pads perturbed as
full films, the top pad left out) is not tested by it: that is the assumption being referenced.

Output (python tests/python/someya_full_film.py):
    grid 40 x 20 (circumferential x half-length intervals per pad):
      S 0.795  eps 0.3020 (0.3)  Kxx 2.1915 (2.25)  Bxx 5.5535 (5.39)  Byy 5.2460 (4.99)   [Kyy -0.0000, Fy/W -1.8e-16, M/W -1.8e-16]
      S 0.316  eps 0.4962 (0.5)  Kxx 3.3240 (3.45)  Bxx 4.6721 (4.67)  Byy 2.0852 (1.98)   [Kyy -0.0000, Fy/W -1.8e-16, M/W -1.8e-16]
      S 0.0987 eps 0.6973 (0.7)  Kxx 5.5166 (5.83)  Bxx 4.4304 (4.55)  Byy 0.6513 (0.619)   [Kyy -0.0000, Fy/W 7.3e-16, M/W 7.3e-16]
      (8.2 s)
    grid 80 x 40 (circumferential x half-length intervals per pad):
      S 0.795  eps 0.3016 (0.3)  Kxx 2.1897 (2.25)  Bxx 5.5541 (5.39)  Byy 5.2530 (4.99)   [Kyy 0.0000, Fy/W -9.3e-16, M/W -9.3e-16]
      S 0.316  eps 0.4958 (0.5)  Kxx 3.3214 (3.45)  Bxx 4.6706 (4.67)  Byy 2.0880 (1.98)   [Kyy 0.0000, Fy/W -1.5e-15, M/W -1.5e-15]
      S 0.0987 eps 0.6971 (0.7)  Kxx 5.5151 (5.83)  Bxx 4.4347 (4.55)  Byy 0.6522 (0.619)   [Kyy -0.0000, Fy/W -1.6e-15, M/W -1.6e-15]
      (33.9 s)
    grid 160 x 80 (circumferential x half-length intervals per pad):
      S 0.795  eps 0.3015 (0.3)  Kxx 2.1893 (2.25)  Bxx 5.5542 (5.39)  Byy 5.2547 (4.99)   [Kyy 0.0000, Fy/W -1.9e-15, M/W -1.9e-15]
      S 0.316  eps 0.4957 (0.5)  Kxx 3.3207 (3.45)  Bxx 4.6702 (4.67)  Byy 2.0887 (1.98)   [Kyy -0.0000, Fy/W 2.4e-15, M/W 2.4e-15]
      S 0.0987 eps 0.6970 (0.7)  Kxx 5.5139 (5.83)  Bxx 4.4337 (4.55)  Byy 0.6524 (0.619)   [Kyy -0.0000, Fy/W 4.0e-15, M/W 4.0e-15]
      (284.3 s)
    Converged: Richardson extrapolation of the three grids (observed order p; outside 1.5-3 the finest grid); databook in ( ):
      S 0.795  eps 0.3015 (0.3; p 2.0)  Kxx 2.189 (2.25; p 2.0)  Bxx 5.554 (5.39; p 2.0)  Byy 5.255 (4.99; p 2.0)  [test's Byy 5.255]
      S 0.316  eps 0.4957 (0.5; p 2.0)  Kxx 3.32 (3.45; p 2.0)  Bxx 4.67 (4.67; p 2.0)  Byy 2.089 (1.98; p 2.0)  [test's Byy 2.089]
      S 0.0987 eps 0.697 (0.7; p 2.0)  Kxx 5.514 (5.83; p 0.3)  Bxx 4.434 (4.55; p nan)  Byy 0.6524 (0.619; p 2.0)  [test's Byy 0.6524]

Mesh convergence of B̄yy (40 → 80 → 160): 5.2460, 5.2530, 5.2547; 2.0852, 2.0880, 2.0887;
0.6513, 0.6522, 0.6524: second order, the 40 × 20 grid within 0.2 % of the extrapolation, which
gives 5.255, 2.089, 0.6524 (tiltpad at the test's 60 × 30 grid prints 5.243, 2.084, 0.651:
−0.23 %). K̄yy is 0 to rounding. K̄xx and B̄xx at S = 0.0987 converge irregularly (pad 0's
cavitation boundary on the grid; changes of 0.1 % or less), so the table gives the finest grid
there. The databook's B̄yy (4.99, 1.98, 0.619) is about 5 % below this full-film value.
"""

import argparse
import re
import sys
import time
from pathlib import Path

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.optimize import brentq

# ---------------------------------------------------------------- the bearing (Someya No. 32)
ARC = np.radians(80.0)  # pad arc
PIVOTS = np.radians([0.0, 90.0, 180.0, 270.0])  # pivot angles from +X (the load), pad 0 under the load
LENGTH_OVER_RADIUS = 2.0  # L/D = 1
# Databook (Someya 1989, Calculation No. 32): S, eps, Kxx, Bxx, Byy.
DATABOOK = [(0.795, 0.3, 2.25, 5.39, 4.99), (0.316, 0.5, 3.45, 4.67, 1.98), (0.0987, 0.7, 5.83, 4.55, 0.619)]
GRIDS = [(40, 20), (80, 40), (160, 80)]  # (circumferential intervals, axial intervals on the half length)
CHECK_GRID = (40, 20)
FD_STEP = 1e-6  # finite-difference step of every displacement / velocity, in units of Cp (and Cp*Omega)


class Pad:
    """One pad's grid and its dimensionless Reynolds equation.

    Nodes theta_i = theta_p - arc/2 + i*dth (i = 0..n, p = 0 at i = 0 and n), Z_j = j*dz on the
    half length Z in [0, L/(2R)] (j = 0: the symmetry plane, dp/dZ = 0; j = m: p = 0). Unknowns:
    i = 1..n-1, j = 0..m-1. Conservative five-point stencil, conductance H^3 at the mid-points in
    theta (H exact there) and at the node in Z; wedge term 6 dH/dtheta as the difference of H between
    the two mid-points; squeeze term 12 dH/dtau at the node."""

    def __init__(self, theta_p, n, m):
        self.tp = theta_p
        self.n, self.m = n, m
        self.dth = ARC / n
        self.dz = 0.5 * LENGTH_OVER_RADIUS / m
        self.th = theta_p - ARC / 2 + self.dth * np.arange(1, n)  # interior nodes
        self.thf = theta_p - ARC / 2 + self.dth * (np.arange(n) + 0.5)  # mid-points i+1/2, i = 0..n-1
        dz2 = self.dz**2
        tz = sp.diags([-np.ones(m - 1), 2.0 * np.ones(m), -np.ones(m - 1)], [-1, 0, 1], format="lil")
        tz[0, 1] = -2.0  # mirror node at j = -1
        self.tz = sp.csr_matrix(tz) / dz2
        self.iz = sp.identity(m, format="csr")
        # Quadrature (trapezoid; p = 0 on the edges), both halves of the length.
        wz = np.full(m, self.dz)
        wz[0] = 0.5 * self.dz
        self.w = 2.0 * self.dth * np.outer(np.ones(n - 1), wz).ravel()
        self.cos = np.repeat(np.cos(self.th), m)
        self.sin = np.repeat(np.sin(self.th), m)
        self.sinp = np.repeat(np.sin(self.th - theta_p), m)

    def film(self, th, q):
        x, y, d = q
        return 1.0 - x * np.cos(th) - y * np.sin(th) - d * np.sin(th - self.tp)

    def system(self, q, qdot):
        """Matrix A and right-hand side b of A p = b (A: minus the discrete operator)."""
        hf = self.film(self.thf, q)
        hn = self.film(self.th, q)
        hdot = -(qdot[0] * np.cos(self.th) + qdot[1] * np.sin(self.th) + qdot[2] * np.sin(self.th - self.tp))
        a = hf**3 / self.dth**2
        tth = sp.diags([-a[1:-1], a[:-1] + a[1:], -a[1:-1]], [-1, 0, 1], format="csr")
        A = (sp.kron(tth, self.iz) + sp.kron(sp.diags(hn**3), self.tz)).tocsr()
        f = 6.0 * (hf[1:] - hf[:-1]) / self.dth + 12.0 * hdot
        return A, -np.repeat(f, self.m)

    def loads(self, p):
        """(Fx, Fy, M) on the journal / about the pivot, units mu*Omega*R^2*(R/Cp)^2 (M also / Rpiv)."""
        wp = self.w * p
        return np.array([-(wp @ self.cos), -(wp @ self.sin), -(wp @ self.sinp)])


def solve_full(A, b):
    return spla.spsolve(A.tocsc(), b)


def solve_lcp(A, b, cav, pad):
    """Swift-Stieber: p >= 0, A p - b >= 0, p (A p - b) = 0, by the primal-dual active-set method
    (p = 0 fixed on the cavitated set, solved directly on the rest: the result is the exact
    solution of the discrete complementarity problem), from the given set; should the set cycle
    (thin films far from the solution), from the set of a projected SOR solution."""
    try:
        return _pdas(A, b, cav, 30)
    except RuntimeError:
        return _pdas(A, b, _psor(A, b, pad) <= 0.0, 200)


def _psor(A, b, pad, omega=1.9, sweeps=20000, tol=1e-10):
    """Red-black projected SOR on the five-point stencil (an M-matrix: converges from p = 0)."""
    N, M = pad.n - 1, pad.m
    diag = A.diagonal().reshape(N, M)
    p = np.zeros((N, M))
    bb = b.reshape(N, M)
    ii, jj = np.meshgrid(np.arange(N), np.arange(M), indexing="ij")
    colours = [(ii + jj) % 2 == c for c in (0, 1)]
    for sweep in range(sweeps):
        change = 0.0
        for colour in colours:
            r = (bb - (A @ p.ravel()).reshape(N, M)) / diag
            new = np.maximum(0.0, p + omega * r)
            change = max(change, np.abs(new - p)[colour].max())
            p[colour] = new[colour]
        if change <= tol * (p.max() + 1e-300):
            break
    return p.ravel()


def _pdas(A, b, cav, iterations):
    cav = cav.copy()
    scale = np.abs(b).max() + 1e-300
    for _ in range(iterations):
        free = ~cav
        p = np.zeros_like(b)
        if free.any():
            p[free] = spla.spsolve(A[free][:, free].tocsc(), b[free])
        w = A @ p - b
        new = (free & (p < 0.0)) | (cav & (w > 1e-13 * scale))
        if np.array_equal(new, cav):
            return p, cav
        cav = new
    raise RuntimeError("active set did not settle")


class Bottom:
    """The loaded pad (pivot under the load) with Swift-Stieber cavitation, warm-started active set."""

    def __init__(self, n, m):
        self.pad = Pad(PIVOTS[0], n, m)
        self.cav = np.zeros((n - 1) * m, dtype=bool)

    def loads(self, q, qdot=(0.0, 0.0, 0.0)):
        A, b = self.pad.system(q, qdot)
        p, cav = solve_lcp(A, b, self.cav, self.pad)
        self.cav = cav
        return self.pad.loads(p)


def equilibrium(bottom, w_bar):
    """Journal x (y = 0: a centred pivot's film force passes through it, along +X) and the bottom pad's
    tilt with M = 0 and Fx = -W (load on pad). Returns x, tilt d (both / Cp)."""
    t40 = np.tan(ARC / 2)

    def tilt(x):
        lo = -x * t40  # at and below this the film diverges everywhere (the pad carries nothing)
        th = np.linspace(1e-6, ARC / 2, 20001)
        hi = np.min((1.0 - x * np.cos(th)) / np.sin(th))  # contact (the film's minimum reaches 0)
        span = hi - lo
        moment = lambda d: bottom.loads((x, 0.0, d))[2]
        a, bb = lo + 0.05 * span, hi - 0.02 * span
        while moment(a) <= 0.0:  # a coarse grid may see no converging film this close to lo
            a += 0.05 * span
        return brentq(moment, a, bb, xtol=1e-13, rtol=1e-13)

    def residual(x):
        return bottom.loads((x, 0.0, tilt(x)))[0] + w_bar

    x = brentq(residual, 0.1, 0.9, xtol=1e-12, rtol=1e-12)
    return x, tilt(x)


def coefficients(loads, q0, h=FD_STEP):
    """K_ab = -dF_a/dq_b, B_ab = -dF_a/dqdot_b by central differences (3x3, dimensionless)."""
    K, B = np.zeros((3, 3)), np.zeros((3, 3))
    for k in range(3):
        e = np.zeros(3)
        e[k] = h
        K[:, k] = -(loads(q0 + e, np.zeros(3)) - loads(q0 - e, np.zeros(3))) / (2 * h)
        B[:, k] = -(loads(q0, e) - loads(q0, -e)) / (2 * h)
    return K, B


def condense(K, B):
    """Synchronous (whirl = spin) impedance of a massless pad, its tilt eliminated: 2x2 complex."""
    Z = K + 1j * B
    return Z[:2, :2] - np.outer(Z[:2, 2], Z[2, :2]) / Z[2, 2]


def solve_row(s, n, m):
    w_bar = LENGTH_OVER_RADIUS / (np.pi * s)  # W / (mu Omega R^2 (R/Cp)^2) for S = mu N L D (R/Cp)^2 / W
    bottom = Bottom(n, m)
    x, d = equilibrium(bottom, w_bar)
    f0 = bottom.loads((x, 0.0, d))
    Zsum = np.zeros((2, 2), complex)
    # Pad 0: cavitating film, perturbed with the complementarity problem re-solved.
    K, B = coefficients(lambda q, qd: bottom.loads(q, qd), np.array([x, 0.0, d]))
    Zsum += condense(K, B)
    # Pads 1 and 3 (pivots at 90 and 270 deg): y = 0, so the journal moves across their pivot lines
    # and their tilt d = -e_t makes the film uniform, h = Cp, p = 0: flooded, perturbed as full films.
    for tp in PIVOTS[[1, 3]]:
        pad = Pad(tp, n, m)
        d_side = x * np.sin(tp)  # -e_t, e_t = -x sin(tp) + y cos(tp)
        q0 = np.array([x, 0.0, d_side])
        assert np.ptp(pad.film(pad.thf, q0)) < 1e-12
        K, B = coefficients(lambda q, qd: pad.loads(solve_full(*pad.system(q, qd))), q0)
        Zsum += condense(K, B)
    # Pad 2 (top): the journal retreats from it (e_r = -x < 0); with a centred pivot its film diverges
    # over the whole arc at any tilt that leaves it carrying nothing: p = 0 and zero coefficients.
    assert top_pad_has_no_loaded_state(x)
    Kb, Bb = Zsum.real / w_bar, Zsum.imag / w_bar
    return dict(eps=x, tilt=d, fy=f0[1] / w_bar, m=f0[2] / w_bar, K=Kb, B=Bb)


def top_pad_has_no_loaded_state(x, tilts=60):
    """The top pad's moment over every tilt from the all-diverging film to contact is <= 0 (on the
    check grid): no tilt balances a load-carrying film, so it carries nothing (not bistable)."""
    pad = Pad(PIVOTS[2], *CHECK_GRID)
    phi = np.linspace(1e-6, ARC / 2, 20001)
    contact = np.min((1.0 + x * np.cos(phi)) / np.sin(phi))
    for d in np.linspace(-x * np.tan(ARC / 2), 0.999 * contact, tilts):
        A, b = pad.system((x, 0.0, d), (0.0, 0.0, 0.0))
        if pad.loads(solve_lcp(A, b, np.zeros(b.size, dtype=bool), pad)[0])[2] > 0.0:
            return False
    return True


def richardson(f):
    """Three values on grids refined by 2: observed order and the extrapolated value."""
    f1, f2, f3 = f
    r = (f1 - f2) / (f2 - f3)
    order = np.log2(r) if r > 1 else float("nan")
    q = 2.0**order if r > 1 else 4.0
    return order, f3 + (f3 - f2) / (q - 1.0)


def test_values():
    """(S, Byy) of the full-film solver as tests/unloaded_pads.rs holds them (its `rows`)."""
    src = (Path(__file__).resolve().parents[1] / "unloaded_pads.rs").read_text()
    body = src.split("fn flooded_pads_damp_as_full_films_on_someyas_load_on_pad_bearing", 1)[1]
    rows = re.findall(r"\(\s*([0-9.]+),\s*([0-9.]+),\s*([0-9.]+),\s*([0-9.]+),\s*([0-9.]+),\s*([0-9.]+)\s*\)", body)
    assert len(rows) >= 3, "the test's rows were not found"
    return [(float(r[0]), float(r[5])) for r in rows[:3]]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--check", action="store_true", help=f"one grid {CHECK_GRID}; exit 1 if Byy differs from the test's by > 0.5 %%")
    args = ap.parse_args()
    grids = [CHECK_GRID] if args.check else GRIDS
    results = {}
    for n, m in grids:
        t = time.time()
        print(f"grid {n} x {m} (circumferential x half-length intervals per pad):")
        for s, eps_tab, kxx, bxx, byy in DATABOOK:
            r = solve_row(s, n, m)
            results[(s, n)] = r
            print(
                f"  S {s:<6} eps {r['eps']:.4f} ({eps_tab})  Kxx {r['K'][0, 0]:.4f} ({kxx})  Bxx {r['B'][0, 0]:.4f} ({bxx})"
                f"  Byy {r['B'][1, 1]:.4f} ({byy})   [Kyy {r['K'][1, 1]:.4f}, Fy/W {r['fy']:.1e}, M/W {r['m']:.1e}]"
            )
        print(f"  ({time.time() - t:.1f} s)")
    if args.check:
        bad = False
        for s, byy_test in test_values():
            byy = results[(s, CHECK_GRID[0])]["B"][1, 1]
            dev = byy / byy_test - 1.0
            ok = abs(dev) <= 5e-3
            bad |= not ok
            print(f"check S {s}: Byy {byy:.4f} vs the test's {byy_test}: {100 * dev:+.2f} % {'ok' if ok else 'FAIL (> 0.5 %)'}")
        sys.exit(1 if bad else 0)
    print("Converged: Richardson extrapolation of the three grids (observed order p; outside 1.5-3 the finest grid); databook in ( ):")
    tests = dict(test_values())
    for s, eps_tab, kxx, bxx, byy in DATABOOK:
        cols = []
        for name, get, tab in [
            ("eps", lambda r: r["eps"], eps_tab),
            ("Kxx", lambda r: r["K"][0, 0], kxx),
            ("Bxx", lambda r: r["B"][0, 0], bxx),
            ("Byy", lambda r: r["B"][1, 1], byy),
        ]:
            order, ext = richardson([get(results[(s, n)]) for n, _ in GRIDS])
            if not 1.5 <= order <= 3.0:  # not in the asymptotic range: the finest grid's value
                ext = get(results[(s, GRIDS[-1][0])])
            cols.append(f"{name} {ext:.4g} ({tab}; p {order:.1f})")
        print(f"  S {s:<6} " + "  ".join(cols) + f"  [test's Byy {tests.get(s)}]")


if __name__ == "__main__":
    main()

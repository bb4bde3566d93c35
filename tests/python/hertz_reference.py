# Hertz pivot contact reference values for tests/pivots.rs, computed independently of tiltpad
# (mpmath, 25 digits: the exact elliptic Hertz solution, Hamrock & Brewe fits, a rocker line
# contact). Run: python tests/python/hertz_reference.py (needs mpmath).
from mpmath import mp, mpf, ellipk, ellipe, findroot, sqrt, log, asinh, quad, pi, diff, nstr
mp.dps = 25

def Estar(E1,n1,E2,n2): return 1/((1-n1**2)/E1 + (1-n2**2)/E2)

# ---------- exact elliptical Hertz (Johnson 1985, Sec. 4.2) ----------
def hertz_exact(F, Es, Ra, Rb):
    """Ra, Rb: principal relative radii (1/Ra = sum of curvatures in dir a, concave negative).
    Returns (delta, a_major, b_minor)."""
    A = 1/(2*Ra); B = 1/(2*Rb)
    if A > B: A, B = B, A          # A <= B ; major axis along the A (smaller curvature) direction
    if abs(B/A-1) < mpf('1e-12'):
        R = 1/(2*A); a = (3*F*R/(4*Es))**(mpf(1)/3); return a*a/R, a, a
    # B/A = [ (1/(1-e^2)) E(e) - K(e) ] / [ K(e) - E(e) ], mpmath uses parameter m = e^2
    f = lambda m: ((ellipe(m)/(1-m)) - ellipk(m))/(ellipk(m)-ellipe(m)) - B/A
    lo, hi = mpf('1e-10'), 1-mpf('1e-18')
    for _ in range(200):
        mid=(lo+hi)/2
        if f(mid) > 0: hi=mid
        else: lo=mid
    m=(lo+hi)/2
    K, E = ellipk(m), ellipe(m)
    a = (3*F*(K-E)/(2*pi*Es*m*A))**(mpf(1)/3)   # semi-major
    b = a*sqrt(1-m)
    delta = 3*F*K/(2*pi*a*Es)
    return delta, a, b

# ---------- Hamrock & Brewe (1983) simplified formulas ----------
def hertz_HB(F, Es, Rx, Ry):
    """Hamrock-Brewe: E' = 2 E*, 1/R = 1/Rx + 1/Ry, alpha_r = Ry/Rx >= 1."""
    if Ry < Rx: Rx, Ry = Ry, Rx
    Ep = 2*Es; R = 1/(1/Rx + 1/Ry); ar = Ry/Rx
    k = mpf('1.0339')*ar**mpf('0.6360')
    Ee = mpf('1.0003') + mpf('0.5968')/ar
    Fe = mpf('1.5277') + mpf('0.6023')*log(ar)
    delta = Fe*((9/(2*Ee*R))*(F/(pi*k*Ep))**2)**(mpf(1)/3)
    Dy = 2*(6*k**2*Ee*F*R/(pi*Ep))**(mpf(1)/3); Dx = 2*(6*Ee*F*R/(pi*k*Ep))**(mpf(1)/3)
    return delta, Dy/2, Dx/2, k

steel = (mpf('2.0e11'), mpf('0.3'))
Es = Estar(*steel, *steel)
print("E* steel-steel (E=200 GPa, nu=0.3) =", nstr(Es,6), "Pa")

cases = []
rb = mpf('0.0127')   # 1-inch ball (radius 12.7 mm) -- illustrative, not from a paper
for Rs in (mpf('0.0130'), mpf('0.0135'), mpf('0.0254')):
    cases.append((f"sphere r={rb*1e3}mm in CYLINDRICAL seat R={Rs*1e3}mm", rb, 1/(1/rb - 1/Rs)))
for Rs in (mpf('0.0130'), mpf('0.0135')):
    R_ = 1/(1/rb - 1/Rs); cases.append((f"ball r={rb*1e3}mm in SPHERICAL socket R={Rs*1e3}mm", R_, R_))
cases.append((f"ball r={rb*1e3}mm on FLAT", rb, rb))
print()
for F in (mpf(500), mpf(5000)):
    print(f"--- load F = {F} N")
    for name, Ra, Rb in cases:
        d, a, b = hertz_exact(F, Es, Ra, Rb)
        dH, aH, bH, kH = hertz_HB(F, Es, Ra, Rb)
        ktan = 3*F/(2*d)
        # finite-difference check of tangent stiffness
        kfd = 1/diff(lambda FF: hertz_exact(FF, Es, Ra, Rb)[0], F)
        p0 = 3*F/(2*pi*a*b)
        print(f"{name}: delta_exact={nstr(d*1e6,6)} um, delta_HB={nstr(dH*1e6,6)} um (err {nstr((dH/d-1)*100,3)}%),"
              f" a={nstr(a*1e3,4)} mm b={nstr(b*1e3,4)} mm (HB {nstr(aH*1e3,4)}/{nstr(bH*1e3,4)}), p0={nstr(p0/1e6,4)} MPa,"
              f" k=3F/2d={nstr(ktan,5)} N/m (FD {nstr(kfd,5)})")

# circular closed form check
F=mpf(1000); R=mpf('0.01')
print("\ncircular: (9F^2/(16E*^2R))^(1/3) =", nstr((9*F**2/(16*Es**2*R))**(mpf(1)/3),10), " exact-routine:", nstr(hertz_exact(F,Es,R,R)[0],10))
print("HB at alpha_r=1 vs exact:", nstr(hertz_HB(F,Es,R,R)[0]/hertz_exact(F,Es,R,R)[0]-1,4))

# ---------- line contact: on-axis half-plane compression ----------
print("\n=== line contact (plane strain) ===")
def halfplane_compression(P, E, nu, b, d):
    p0 = 2*P/(pi*b)
    sz = lambda z: -p0*b/sqrt(b*b+z*z)
    sx = lambda z: -(p0/b)*((b*b+2*z*z)/sqrt(b*b+z*z) - 2*z)
    ez = lambda z: ((1-nu**2)*sz(z) - nu*(1+nu)*sx(z))/E
    return -quad(ez, [0, b, 10*b, d])
def halfplane_closed(P, E, nu, b, d):
    return 2*P*(1-nu**2)/(pi*E)*(log(2*d/b) - nu/(2*(1-nu)))
E, nu = steel
P = mpf(2e5); Rstar = mpf('0.05'); b = sqrt(4*P*Rstar/(pi*Es))
for d in (mpf('0.01'), mpf('0.025')):
    print(f"d={d}: numeric={nstr(halfplane_compression(P,E,nu,b,d)*1e6,8)} um, closed={nstr(halfplane_closed(P,E,nu,b,d)*1e6,8)} um")

def rocker(F, L, R1, R2, E1, n1, E2, n2, d1, d2):
    """Rocker (convex radius R1) in concave seat R2 (R2=inf for flat); half-plane datum depths d1 (pad), d2 (housing)."""
    Es_ = Estar(E1,n1,E2,n2)
    Rst = 1/(1/R1 - (0 if R2 is None else 1/R2))
    P = F/L; b = sqrt(4*P*Rst/(pi*Es_)); p0 = 2*P/(pi*b)
    dl = halfplane_closed(P,E1,n1,b,d1) + halfplane_closed(P,E2,n2,b,d2)
    # tangent compliance
    c = 2*(1-n1**2)/(pi*E1*L)*(log(2*d1/b) - mpf(1)/2 - n1/(2*(1-n1))) + 2*(1-n2**2)/(pi*E2*L)*(log(2*d2/b) - mpf(1)/2 - n2/(2*(1-n2)))
    return dl, 1/c, b, p0, Rst
print()
for F in (mpf(500), mpf(5000), mpf(20000)):
    for (R1,R2) in ((mpf('0.030'),mpf('0.060')), (mpf('0.030'),None)):
        dl, k, b, p0, Rst = rocker(F, mpf('0.040'), R1, R2, E, nu, E, nu, mpf('0.015'), mpf('0.025'))
        kfd = 1/diff(lambda FF: rocker(FF, mpf('0.040'), R1, R2, E, nu, E, nu, mpf('0.015'), mpf('0.025'))[0], F)
        print(f"rocker R1=30mm in seat R2={'flat' if R2 is None else str(R2*1e3)+'mm'}, L=40mm, d_pad=15mm, d_housing=25mm, F={F} N: "
              f"R*={nstr(Rst*1e3,4)} mm, b={nstr(b*1e6,4)} um, p0={nstr(p0/1e6,4)} MPa, delta={nstr(dl*1e6,4)} um, "
              f"k_t={nstr(k,4)} N/m (FD {nstr(kfd,4)}), secant F/delta={nstr(F/dl,4)} N/m")
# Johnson-type full-cylinder compression for comparison (centre to contact), per body
def johnson_cyl(F,L,R,E,nu,b): return F*(1-nu**2)/(pi*E*L)*(2*log(4*R/b)-1)
F=mpf(5000); L=mpf('0.04'); R1=mpf('0.03'); Rst=1/(1/R1-1/mpf('0.06')); b=sqrt(4*(F/L)*Rst/(pi*Es))
print("Johnson cylinder-centre compression of a 30 mm rocker at 5 kN, L=40 mm:", nstr(johnson_cyl(F,L,R1,E,nu,b)*1e6,5),"um;",
      "half-plane model with d=R1:", nstr(halfplane_closed(F/L,E,nu,b,R1)*1e6,5),"um")

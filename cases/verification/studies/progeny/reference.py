#!/usr/bin/env python3
"""Study (PROGENY_HIGH_ENERGY.md): the UFRJ reference of the drop-weight fragmentation case by
hand, independent of the C++ (breakage/Progeny.hpp, cases/verification/driver/Comparison.cpp):
P0 (3.7)-(3.9), E50b (3.25), t10 (3.23), tn (3.26) for copper ore (cases/materials.yaml), at
d = 4.75, 5.5, 6.3 mm and averaged P0*m-weighted over a uniform size draw in [4.75, 6.3] mm
(mass ~ d^3), as the driver weights it. Also the primary progeny (3.44) truncated at r_b d."""
import math

A, bp = 67.7, 0.029
einf, d0, phi, sigma = 213.5, 8.073, 1.219, 0.799
ab = {1.2: (0.51, 11.95), 1.5: (1.07, 13.87), 2: (1.01, 8.09), 4: (1.08, 3.03), 25: (1.01, 0.53),
      50: (1.03, 0.36), 75: (1.03, 0.30)}

def betacf(a, b, x):
    # Lentz continued fraction (Numerical Recipes betacf)
    qab, qap, qam = a + b, a + 1, a - 1
    c, d = 1.0, 1 - qab * x / qap
    d = 1 / d if abs(d) > 1e-300 else 1e300
    h = d
    for m in range(1, 400):
        m2 = 2 * m
        aa = m * (b - m) * x / ((qam + m2) * (a + m2))
        d = 1 + aa * d; c = 1 + aa / c; d = 1 / d; h *= d * c
        aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))
        d = 1 + aa * d; c = 1 + aa / c; d = 1 / d; de = d * c; h *= de
        if abs(de - 1) < 1e-15: break
    return h

def ibeta(a, b, x):
    if x <= 0: return 0.0
    if x >= 1: return 1.0
    lbt = math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) + b * math.log(1 - x)
    if x < (a + 1) / (a + b + 2): return math.exp(lbt) * betacf(a, b, x) / a
    return 1 - math.exp(lbt) * betacf(b, a, 1 - x) / b

def Phi(z): return 0.5 * math.erfc(-z / math.sqrt(2))
def Phiinv(p):
    lo, hi = -40.0, 40.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if Phi(mid) < p: lo = mid
        else: hi = mid
    return 0.5 * (lo + hi)

def em50(d): return einf * (1 + (d0 / d) ** phi)
def p0(e, d): return Phi(math.log(e / em50(d)) / sigma)
def e50b(e, d): return em50(d) * math.exp(sigma * Phiinv(0.5 * p0(e, d)))  # = exp(sqrt2 sigma erfinv(P0-1))
def t10(e, d): return A * (1 - math.exp(-bp * e / e50b(e, d)))
def tn(n, t): return 100 * ibeta(*ab[n], t / 100)

def dist(t):
    """(size ratio n, passing) points of the progeny of fineness t10 = t, as Progeny.hpp."""
    pts = [(1, 100.0)]
    for n in (1.2, 1.5, 2, 4, 10, 25, 50, 75):
        v = t if n == 10 else tn(n, t)
        pts.append((n, min(v, pts[-1][1])))
    return pts

def passing(pts, n):
    """percent passing d/n, linear in ln size between points; power tail below d/75."""
    if n <= 1: return 100.0
    for (n1, p1), (n2, p2) in zip(pts, pts[1:]):
        if n <= n2:
            w = math.log(n2 / n) / math.log(n2 / n1)
            return p2 + w * (p1 - p2)
    m = max(0.1, math.log(pts[-2][1] / pts[-1][1]) / math.log(75 / 50))
    return pts[-1][1] * (75 / n) ** m

if __name__ == "__main__":
    print("per size:  E   d   Em50   P0   E50b   t10   t4   t2")
    for e in (750, 1500, 2000, 3000):
        for d in (4.75, 5.5, 6.3):
            t = t10(e, d)
            print(f"{e:5d} {d:4.2f} {em50(d):7.1f} {p0(e,d):.4f} {e50b(e,d):7.1f} {t:6.3f} {tn(4,t):6.3f} {tn(2,t):6.3f}")
    print("\nweighted as the driver (P0 m, uniform d in [4.75, 6.3], m ~ d^3):")
    N = 2000
    for e in (150, 250, 400, 550, 750, 1000, 1500, 2000, 3000):
        w = s10 = s4 = s2 = 0
        for k in range(N):
            d = 4.75 + (k + 0.5) * (6.3 - 4.75) / N
            ww = p0(e, d) * d ** 3
            t = t10(e, d)
            w += ww; s10 += ww * t; s4 += ww * tn(4, t); s2 += ww * tn(2, t)
        print(f"{e:5d}  t10 {s10/w:6.3f}  t4 {s4/w:6.3f}  t2 {s2/w:6.3f}")
    t = A * (1 - math.exp(-bp))
    pts = dist(t)
    print(f"\nprimary (3.44): t10 = {t:.4f}; t1.2 {pts[1][1]:.3f} t1.5 {pts[2][1]:.3f} t2 {pts[3][1]:.3f} t4 {pts[4][1]:.3f}")
    for rb in (0.05, 0.1, 0.025):
        P = passing(pts, 1 / rb)
        tr = lambda n: 100 * (passing(pts, n) - P) / (100 - P)
        print(f"truncated at r_b = {rb}: P(r_b d) = {P:.3f};  t2 {tr(2):.3f}  t4 {tr(4):.3f}  t10 {tr(10):.3f}")

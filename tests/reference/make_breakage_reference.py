#!/usr/bin/python3
"""Independent reference values for the breakage-model tests (tests/breakage/).

Computes, with mpmath at 40 significant digits, the equations of shared/spec/BREAKAGE_MODEL.md
for the four ores of shared/spec/MATERIALS_AND_CASES.md, and prints them as a C++ header:

    /usr/bin/python3 tests/reference/make_breakage_reference.py > tests/breakage/BreakageReference.hpp

Nothing here uses oredem's code: every root is found by plain bisection in mpmath, the regularized
incomplete beta function is mpmath's betainc, the normal quantile comes from mpmath's erfinv.
Inputs are Python floats (doubles); mpmath converts them exactly, so the references are for
exactly the double inputs the C++ tests pass.
"""
import mpmath as mp

mp.mp.dps = 40

# ---- ore parameters (MATERIALS_AND_CASES.md; d0 converted mm -> m) ----
ORES = {
    "copper": dict(e_inf=213.5, d0=8.073e-3, phi=1.219, sigma=0.799, gamma=5.0, A=67.7, b=0.029,
                   ab=[(0.51, 11.95), (1.07, 13.87), (1.01, 8.09), (1.08, 3.03), (1.01, 0.53),
                       (1.03, 0.36), (1.03, 0.30)]),
    "granulite": dict(e_inf=130.7, d0=1.10e-3, phi=1.990, sigma=0.903, gamma=5.4, A=47.5, b=0.027,
                      ab=[(0.43, 10.26), (0.92, 10.74), (1.31, 9.15), (1.18, 2.97), (0.93, 0.49),
                          (0.92, 0.39), (0.90, 0.31)]),
    "limestone1": dict(e_inf=7.0, d0=100e-3, phi=0.8, sigma=0.801, gamma=5.4, A=53.3, b=0.033,
                       ab=[(0.19, 7.78), (0.56, 7.51), (0.78, 5.55), (1.12, 3.01), (1.17, 0.54),
                           (1.43, 0.40), (1.92, 0.42)]),
    "limestone2": dict(e_inf=150.0, d0=0.79e-3, phi=1.3, sigma=0.600, gamma=5.0, A=63.4, b=0.033,
                       ab=[(0.08, 8.76), (0.56, 7.48), (1.31, 7.57), (1.21, 3.03), (0.98, 0.50),
                           (0.98, 0.31), (0.95, 0.22)]),
}
ORE_ORDER = ["copper", "granulite", "limestone1", "limestone2"]
TN_RATIOS = [1.2, 1.5, 2.0, 4.0, 25.0, 50.0, 75.0]


def f(x):
    return mp.mpf(x)


def em50(o, d):  # (3.9)
    return f(o["e_inf"]) * (1 + (f(o["d0"]) / f(d)) ** f(o["phi"]))


def estar(e, emax):  # (3.8)
    e = f(e)
    return e if emax == 0 else f(emax) * e / (f(emax) - e)


def p0(o, e, d, emax=0.0):  # (3.7)
    if e <= 0:
        return mp.mpf(0)
    if emax > 0 and e >= emax:
        return mp.mpf(1)
    z = (mp.log(estar(e, emax)) - mp.log(em50(o, d))) / mp.sqrt(2 * f(o["sigma"]) ** 2)
    return mp.erfc(-z) / 2  # not (1 + erf(z))/2, which loses the digits of the lower tail


def norm_ppf(p):
    """Standard normal quantile by bisection on log Phi (exact in the far tails, unlike erfinv(2p-1))."""
    p = f(p)
    if p > mp.mpf(1) / 2:
        return -norm_ppf(1 - p)
    lp = mp.log(p)
    return bisect(lambda x: mp.log(mp.erfc(-x / mp.sqrt(2)) / 2) - lp, mp.mpf(-45), mp.mpf(0), 150)


def inv_p0(o, u, d, emax=0.0):
    es = em50(o, d) * mp.exp(f(o["sigma"]) * norm_ppf(u))
    return es if emax == 0 else es * f(emax) / (f(emax) + es)


def bisect(g, lo, hi, n=160):
    glo = g(lo)
    for _ in range(n):
        mid = (lo + hi) / 2
        gm = g(mid)
        if (gm < 0) == (glo < 0):
            lo, glo = mid, gm
        else:
            hi = mid
    return (lo + hi) / 2


def damage(r, gamma):  # root of (3.20) in [0, 1)
    r, g = f(r), f(gamma)
    return bisect(lambda D: D - (2 * g / (2 * g + 5 - 5 * D) * r) ** (2 * g / 5), mp.mpf(0), mp.mpf(1), 140)


def ibeta(a, b, x):
    return mp.betainc(f(a), f(b), 0, f(x), regularized=True)


def median_broken(o, ek, d, emax=0.0):
    """(3.25): E50b = E50 exp(sqrt2 sigma erfinv(P0 - 1)), in E* space, mapped back through (3.8)."""
    P = p0(o, ek, d, emax)
    with mp.workdps(120):  # P - 1 must keep the digits of a small P
        es = em50(o, d) * mp.exp(mp.sqrt(2) * f(o["sigma"]) * mp.erfinv(P - 1))
    return es if emax == 0 else es * f(emax) / (f(emax) + es)


def t10_ufrj(o, ek, d, emax=0.0):  # (3.23)
    return f(o["A"]) * (1 - mp.exp(-f(o["b"]) * f(ek) / median_broken(o, ek, d, emax)))


def once_damaged(e0, ek, gamma):
    return e0 * (1 - damage(ek / e0, gamma))


def critical_energies(ek, gamma, n):
    """Ecrit_1 = Ek; Ecrit_k solves E0 (1 - D(Ek/E0)) = Ecrit_{k-1} (bisection in log E0)."""
    ek = f(ek)
    out = [ek]
    for _ in range(1, n):
        target = out[-1]
        lo, hi = mp.log(ek), mp.log(2 * target + ek)
        while once_damaged(mp.exp(hi), ek, gamma) < target:
            hi += 1
        mp.mp.dps = 30  # the inner damage bisection need not carry 40 digits here
        x = bisect(lambda le: once_damaged(mp.exp(le), ek, gamma) - target, lo, hi, 75)
        mp.mp.dps = 40
        out.append(mp.exp(x))
    return out


def progeny_points(o, d, t10):
    """The 9 points of the progeny distribution as tests/breakage expects them."""
    d, t10 = f(d), f(t10)
    ratios = [1, 1.2, 1.5, 2, 4, 10, 25, 50, 75]
    tn = [100 * ibeta(a, b, t10 / 100) for (a, b) in o["ab"]]
    passing = [mp.mpf(100)] + tn[:4] + [t10] + tn[4:]
    for k in range(1, 9):  # non-increasing with decreasing size
        passing[k] = min(passing[k], passing[k - 1])
    sizes = [d / f(r) for r in ratios]
    return sizes, passing


def progeny_cdf(sizes, passing, s, min_tail=mp.mpf("0.1")):
    s = f(s)
    if s >= sizes[0]:
        return mp.mpf(100)
    if s <= 0:
        return mp.mpf(0)
    for k in range(8):
        if s >= sizes[k + 1]:
            w = mp.log(s / sizes[k + 1]) / mp.log(sizes[k] / sizes[k + 1])
            return passing[k + 1] + w * (passing[k] - passing[k + 1])
    if passing[8] <= 0:
        return mp.mpf(0)
    m = min_tail
    if passing[7] > 0:
        m = max(m, mp.log(passing[7] / passing[8]) / mp.log(sizes[7] / sizes[8]))
    return passing[8] * (s / sizes[8]) ** m


def num(x):
    return mp.nstr(x, 25, min_fixed=-mp.inf, max_fixed=mp.inf) if x != 0 else "0.0"


def lit(x):
    s = mp.nstr(f(x), 22)
    if "." not in s and "e" not in s:
        s += ".0"
    return s


def arr(name, rows, cols):
    print(f"// {cols}")
    print(f"inline constexpr double {name}[][{len(rows[0])}] = {{")
    for r in rows:
        print("    {" + ", ".join(lit(v) for v in r) + "},")
    print("};")
    print()


def main():
    print("#pragma once")
    print("/// \\file")
    print("/// \\brief Reference values for the breakage tests, computed with mpmath (40 digits) by")
    print("///   /usr/bin/python3 tests/reference/make_breakage_reference.py > tests/breakage/BreakageReference.hpp")
    print("/// Generated file: do not edit by hand. Ore order: copper, granulite, limestone #1, limestone #2.")
    print()
    print("namespace oredem::breakage::reference {")
    print()

    # (3.9) median fracture energy, d >> d0 and d << d0 included
    sizes = [1e-6, 2.0e-3, 5.5e-3, 37.5e-3, 10.0]
    rows = [[i, d, em50(ORES[k], d)] for i, k in enumerate(ORE_ORDER) for d in sizes]
    arr("kMedianEnergy", rows, "ore, d (m), Em50 (J/kg)  (3.9)")

    # (3.7) CDF, no truncation, E from 1e-3 to 1e3 times Em50
    rows = []
    for i, k in enumerate(ORE_ORDER):
        for d in (5.5e-3, 37.5e-3):
            m = float(em50(ORES[k], d))
            for fac in (1e-3, 0.05, 0.5, 1.0, 2.0, 10.0, 1e3):
                e = m * fac
                rows.append([i, d, e, 0.0, p0(ORES[k], e, d)])
    # (3.7)-(3.8) with truncation Emax: close to and far below Emax
    for i, k in enumerate(ORE_ORDER):
        d = 5.5e-3
        m = float(em50(ORES[k], d))
        emax = 3.0 * m
        for fac in (1e-3, 0.1, 0.5, 1.0, 2.0, 2.9, 2.999999):
            e = m * fac
            rows.append([i, d, e, emax, p0(ORES[k], e, d, emax)])
    arr("kCdf", rows, "ore, d (m), E (J/kg), Emax (J/kg, 0 = none), P0  (3.7)-(3.8)")

    # inverse CDF (sampling)
    rows = []
    for i, k in enumerate(ORE_ORDER):
        d = 5.5e-3
        m = float(em50(ORES[k], d))
        for emax in (0.0, 3.0 * m):
            for u in (1e-12, 1e-3, 0.1, 0.5, 0.9, 0.999, 1 - 1e-9):
                rows.append([i, d, u, emax, inv_p0(ORES[k], u, d, emax)])
    arr("kInverseCdf", rows, "ore, d (m), u, Emax (J/kg, 0 = none), E with P0(E) = u")

    # inverse standard normal CDF
    ps = [1e-300, 1e-100, 1e-20, 1e-10, 1e-5, 1e-3, 0.02425, 0.03, 0.1, 0.3, 0.5, 0.7, 0.9, 0.97,
          0.999, 1 - 1e-10]
    arr("kNormalQuantile", [[p, norm_ppf(p)] for p in ps], "p, x with Phi(x) = p")
    ys = [-0.999999, -0.9, -0.5, -0.1, 0.0, 0.3, 0.8, 0.99]
    arr("kErfinv", [[y, mp.erfinv(f(y))] for y in ys], "y, erfinv(y)")

    # (3.20) damage
    rows = []
    for g in (2.5, 5.0, 5.4, 7.5, 10.0):
        for r in (1e-6, 0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99, 0.999, 0.9999):
            rows.append([g, r, damage(r, g)])
    arr("kDamage", rows, "gamma, Ek/E, D*  (3.20)")

    # (3.26) incomplete beta for every (alpha, beta) of the four ores
    rows = []
    for i, k in enumerate(ORE_ORDER):
        for j, (a, b) in enumerate(ORES[k]["ab"]):
            for x in (1e-4, 0.01, 0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 0.9, 0.99, 0.9999):
                rows.append([a, b, x, ibeta(a, b, x)])
    arr("kIncompleteBeta", rows, "alpha, beta, x, I_x(alpha, beta)  (3.26)")

    # (3.23)-(3.26) UFRJ single impact: P0, E50b, t10, tn of the broken particles
    rows = []
    for i, k in enumerate(ORE_ORDER):
        o = ORES[k]
        for d, emax in ((5.5e-3, 0.0), (37.5e-3, 0.0), (5.5e-3, 3.0 * float(em50(o, 5.5e-3)))):
            m = float(em50(o, d))
            for fac in (0.01, 0.2, 1.0, 3.0, 1e6 if emax == 0 else 2.99):
                ek = m * fac
                t10 = t10_ufrj(o, ek, d, emax)
                tn = [100 * ibeta(a, b, t10 / 100) for (a, b) in o["ab"]]
                rows.append([i, d, emax, ek, p0(o, ek, d, emax), median_broken(o, ek, d, emax), t10] + tn)
    arr("kUfrj", rows, "ore, d, Emax, Ek, P0(Ek), E50b (3.25), t10 (3.23), t1.2 t1.5 t2 t4 t25 t50 t75 (3.26)")

    # progeny distribution of a 37.5 mm parent at three t10 (cumulative passing, percent)
    rows = []
    d = 37.5e-3
    for i, k in enumerate(ORE_ORDER):
        for t10 in (5.0, 20.0, 45.0):
            sz, pa = progeny_points(ORES[k], d, t10)
            for s in (d * 2, d, d / 1.1, d / 1.2, d / 3, d / 10, d / 12, d / 60, d / 75, d / 200, d / 1e4):
                rows.append([i, t10, s, progeny_cdf(sz, pa, s)])
    arr("kProgeny", rows, "ore, t10, size (m), cumulative passing (percent) of a 37.5 mm parent")

    # repeated impacts: exact cumulative fraction broken after n = 1..20 impacts
    cases = [("copper", 37.5e-3, 85.6, 5.0), ("limestone1", 37.5e-3, 9.4, 5.4),
             ("limestone1", 37.5e-3, 9.4, 2.5), ("limestone1", 37.5e-3, 9.4, 10.0)]
    rows = []
    for (k, d, ek, g) in cases:
        ec = critical_energies(ek, g, 20)
        rows.append([ORE_ORDER.index(k), d, ek, g] + [p0(ORES[k], e, d) for e in ec])
    arr("kRepeatedImpacts", rows, "ore, d, Ek, gamma, cumulative broken after 1..20 impacts")

    # Ab-t10 (3.39)-(3.42) with made-up parameters M = 50 %, S = 0.0125 kg/J, d_ref = 10 mm,
    # E_min,ref = 4 J/kg
    M, S, dref, eref = f(50.0), f(0.0125), f(10e-3), f(4.0)
    rows = []
    for d in (5.5e-3, 37.5e-3):
        for ek in (0.5, 3.0, 12.0, 80.0):
            emin = eref * dref / f(d)
            inc = max(mp.mpf(0), f(ek) - emin)
            for n in (1, 5):
                ec = n * inc
                rows.append([d, ek, n, emin, ec, 1 - mp.exp(-S * f(d) / dref * ec),
                             M * (1 - mp.exp(-S * f(d) / dref * ec))])
    arr("kAbT10", rows, "d, Ek, impacts n, Emin (3.42), Ecum after n, P (3.39), t10 (3.40); M=50 S=0.0125 dref=0.01 Eminref=4")

    print("}  // namespace oredem::breakage::reference")


if __name__ == "__main__":
    main()

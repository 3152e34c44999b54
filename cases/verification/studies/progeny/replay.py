#!/usr/bin/env python3
"""Study (PROGENY_HIGH_ENERGY.md): replay of a DEM run's breakage events with a chosen primary
progeny. For one original o, every cut event e (parent size d_e, mass m_e) puts m_e P(s / d_e) of
mass below the sieve s, where P is the cumulative cell distribution of a cut (fraction of the
parent's mass in cells of sieve size <= s); a fragment that broke again was counted among its
parent's cells and is counted again in its own cells, so where its own size d_e <= s its mass
m_e is taken off once:
    passing_o(s) = sum_e m_e P(s / d_e) - sum_{e of generation >= 1, d_e <= s} m_e.
This is exact when P is each cut's own distribution; with the mean P of many cuts it is the
expected passing of the same set of events. Replacing P by the requested truncated progeny
gives the t-values the same events would give if every cut were exactly as asked.
    python3 replay.py RUN_DIR [r_b]
P tables: 'requested' (reference.py, truncated at r_b d) and the measured cut tables below
(`oredem report cut-progeny` with OREDEM_STUDY_CUT_RATIOS, see PROGENY_HIGH_ENERGY.md)."""
import csv, math, os, sys
from collections import defaultdict
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import reference as ref

RATIOS = [1.2, 1.5, 2, 3, 4, 6, 10, 15, 20, 30, 50]
# measured percent passing d/n of the cells of 400 cuts (filled in from the report runs)
MEASURED = {}
tables_path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "cut_tables.csv")
if os.path.exists(tables_path):
    for r in csv.DictReader(open(tables_path)):
        MEASURED[r["name"]] = [float(r[f"n{n:g}"]) for n in RATIOS]

def table_P(values):
    pts = [(1.0, 100.0)] + list(zip(RATIOS, values))
    def P(x):  # x = s / d_e (fraction), returns fraction passing
        if x >= 1: return 1.0
        n = 1 / x
        for (n1, p1), (n2, p2) in zip(pts, pts[1:]):
            if n <= n2:
                w = math.log(n2 / n) / math.log(n2 / n1)
                return (p2 + w * (p1 - p2)) / 100
        return pts[-1][1] / 100 * (pts[-1][0] / n)  # tail: linear in size
    return P

def requested_P(rb):
    pts = ref.dist(ref.A * (1 - math.exp(-ref.bp)))
    P0 = ref.passing(pts, 1 / rb)
    def P(x):
        if x >= 1: return 1.0
        if x < rb: return 0.0
        return (ref.passing(pts, 1 / x) - P0) / (100 - P0)
    return P

def replay(run_dir, P, P_first=None):
    ev = [e for e in csv.DictReader(open(os.path.join(run_dir, "study_breakage_log.csv"))) if e["cut"] == "1"]
    per = defaultdict(list)
    for e in ev: per[e["origin"]].append(e)
    out = {}
    for n in (10, 4, 2):
        num = den = 0.0
        for o, v in per.items():
            g0 = [e for e in v if e["generation"] == "0"]
            if not g0: continue
            d0, m0 = float(g0[0]["size_m"]), float(g0[0]["mass_kg"])
            s = d0 / n
            acc = 0.0
            for e in v:
                de, me = float(e["size_m"]), float(e["mass_kg"])
                acc += me * (P_first if (P_first and e["generation"] == "0") else P)(s / de)
                if e["generation"] != "0" and de <= s: acc -= me
            num += acc; den += m0
        out[n] = 100 * num / den
    return out

if __name__ == "__main__":
    run_dir = sys.argv[1]
    rb = float(sys.argv[2]) if len(sys.argv) > 2 else 0.05
    rows = [("requested (truncated at r_b d)", requested_P(rb))] + [(k, table_P(v)) for k, v in MEASURED.items()]
    if len(MEASURED) == 2:
        (k1, v1), (k2, v2) = MEASURED.items()
        rows.append((f"{k1} (gen 0), {k2} (gen >= 1)", (table_P(v2), table_P(v1))))
    for name, P in rows:
        t = replay(run_dir, *P) if isinstance(P, tuple) else replay(run_dir, P)
        print(f"{run_dir}: P = {name:32s} t10 {t[10]:6.2f}  t4 {t[4]:6.2f}  t2 {t[2]:6.2f}")

#!/usr/bin/env python3
"""Table of the BELOW_E50.md study from the runs' verification.csv and summary.csv:
    python3 cases/verification/studies/below_e50_table.py out/e50
reads out/e50/{none,none_runs48,none_runs32,damage,stored_energy}/ (those present; the
none_runs* are the null variants: rule none, the stations split over more simulations).
t4 and t2 (+- standard error, percentage points) against the UFRJ model and their deviation
sim/model - 1; P(E) = broken / particles per energy against P0(E)."""
import csv, sys, os

root = sys.argv[1] if len(sys.argv) > 1 else "out/e50"
variants = [v for v in ("none", "none_runs48", "none_runs32", "damage", "stored_energy") if os.path.exists(os.path.join(root, v, "verification.csv"))]
per = int(sys.argv[2]) if len(sys.argv) > 2 else 96
rows = {v: list(csv.DictReader(open(os.path.join(root, v, "verification.csv")))) for v in variants}
summ = {v: dict(csv.reader(open(os.path.join(root, v, "summary.csv")))) for v in variants}

print("| E J/kg | P0 | rule | broken | P(E) | t4 +- se | t4 model | t4 dev | t2 +- se | t2 model | t2 dev | verdict |")
print("|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---|")
for k, r0 in enumerate(rows[variants[0]]):
    for v in variants:
        r = rows[v][k]
        f = lambda key: float(r[key])
        d4 = f("t4") / f("t4_model") - 1
        d2 = f("t2") / f("t2_model") - 1
        print(f"| {r['energy_J_per_kg']} | {f('analytical'):.3f} | {v} | {r['n_particles']} | {int(r['n_particles'])/per:.3f} | "
              f"{f('t4'):.2f} +- {f('t4_se'):.2f} | {f('t4_model'):.2f} | {d4:+.0%} | "
              f"{f('t2'):.2f} +- {f('t2_se'):.2f} | {f('t2_model'):.2f} | {d2:+.0%} | {r['verdict']} |")
print()
print("| rule | wall time s | steps | breakage events | rows failed |")
print("|---|---:|---:|---:|---:|")
for v in variants:
    s = summ[v]
    print(f"| {v} | {float(s['wall_time_s']):.0f} | {s['steps']} | {s['breakage_events']} | {s['rows_failed']} |")

# The per-energy runs of run_below_e50.sh (OUT/per_energy/<rule>_<E>/), if present: the same
# originals for every rule at each energy.
pe = os.path.join(root, "per_energy")
if os.path.isdir(pe):
    print()
    print("Per energy (run_below_e50.sh: the same originals for every rule at each energy):")
    print()
    print("| E J/kg | P0 | rule | broken | P(E) | t4 +- se | t4 model | t4 dev | t2 +- se | t2 model | t2 dev | verdict | wall s |")
    print("|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|")
    for e in (150, 250, 400, 550, 750, 1000, 1500, 2000, 3000):
        for v in ("none", "damage", "stored_energy"):
            f_csv = os.path.join(pe, f"{v}_{e}", "verification.csv")
            if not os.path.exists(f_csv):
                continue
            r = list(csv.DictReader(open(f_csv)))[0]
            s = dict(csv.reader(open(os.path.join(pe, f"{v}_{e}", "summary.csv"))))
            f = lambda key: float(r[key])
            d4 = f("t4") / f("t4_model") - 1
            d2 = f("t2") / f("t2_model") - 1
            print(f"| {e} | {f('analytical'):.3f} | {v} | {r['n_particles']} | {int(r['n_particles'])/per:.3f} | "
                  f"{f('t4'):.2f} +- {f('t4_se'):.2f} | {f('t4_model'):.2f} | {d4:+.0%} | "
                  f"{f('t2'):.2f} +- {f('t2_se'):.2f} | {f('t2_model'):.2f} | {d2:+.0%} | {r['verdict']} | {float(s['wall_time_s']):.0f} |")
    # Summary per rule: mean |deviation| of t4 and t2 below E50 (P0 < 0.5) and the barred rows failed.
    print()
    print("| rule | mean abs t4 dev, E < E50 | mean abs t2 dev, E < E50 | mean abs t4 dev, E >= E50 | mean abs t2 dev, E >= E50 | barred rows failed |")
    print("|---|---:|---:|---:|---:|---:|")
    for v in ("none", "damage", "stored_energy"):
        lo4, lo2, hi4, hi2, failed = [], [], [], [], 0
        for e in (150, 250, 400, 550, 750, 1000, 1500, 2000, 3000):
            f_csv = os.path.join(pe, f"{v}_{e}", "verification.csv")
            if not os.path.exists(f_csv):
                continue
            r = list(csv.DictReader(open(f_csv)))[0]
            d4 = abs(float(r["t4"]) / float(r["t4_model"]) - 1)
            d2 = abs(float(r["t2"]) / float(r["t2_model"]) - 1)
            if float(r["analytical"]) < 0.5:
                lo4.append(d4); lo2.append(d2)
            else:
                hi4.append(d4); hi2.append(d2)
            failed += r["verdict"] == "fail"
        m = lambda x: f"{sum(x) / len(x):.0%} ({len(x)})" if x else "-"
        print(f"| {v} | {m(lo4)} | {m(lo2)} | {m(hi4)} | {m(hi2)} | {failed} |")

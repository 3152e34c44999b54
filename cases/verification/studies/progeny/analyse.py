#!/usr/bin/env python3
"""Study (PROGENY_HIGH_ENERGY.md): summary of one or more `oredem run` output folders of the
reduced drop-weight fragmentation cases: t10, t4, t2 +- standard error (from verification.csv)
and, when the run wrote study_breakage_log.csv (OREDEM_STUDY_BREAKAGE_LOG=1), the breakage
events per broken original, the generations, and the mass broken per generation.
    python3 analyse.py DIR [DIR ...]"""
import csv, os, sys
from collections import defaultdict

for d in sys.argv[1:]:
    rows = list(csv.DictReader(open(os.path.join(d, "verification.csv"))))
    for r in rows:
        f = lambda k: float(r[k])
        print(f"{d}: E {r['energy_J_per_kg']} broken {r.get('broken', r.get('n_particles'))}: "
              f"t10 {f('t10'):.2f} +- {f('t10_se'):.2f} ({f('t10_model'):.2f})  "
              f"t4 {f('t4'):.2f} +- {f('t4_se'):.2f} ({f('t4_model'):.2f})  "
              f"t2 {f('t2'):.2f} +- {f('t2_se'):.2f} ({f('t2_model'):.2f})")
    log = os.path.join(d, "study_breakage_log.csv")
    if not os.path.exists(log): continue
    ev = list(csv.DictReader(open(log)))
    per = defaultdict(list)
    unknown = 0
    for e in ev:
        if e["cut"] != "1": continue
        per[e["origin"]].append(e)
        unknown += int(e["generation"]) < 0
    n = len(per)
    events = sum(len(v) for v in per.values())
    maxg = [max(int(e["generation"]) for e in v) for v in per.values()]
    bygen = defaultdict(lambda: [0, 0.0])  # count, mass / original mass
    omass = {o: max(float(e["mass_kg"]) for e in v if e["generation"] == "0") if any(e["generation"] == "0" for e in v) else None
             for o, v in per.items()}
    for o, v in per.items():
        for e in v:
            g = int(e["generation"])
            bygen[g][0] += 1
            if omass[o]: bygen[g][1] += float(e["mass_kg"]) / omass[o]
    print(f"   cut originals {n}, cut events {events} ({events / max(n,1):.1f} per original), "
          f"unresolved generations {unknown}; max generation per original: mean {sum(maxg)/max(n,1):.2f}, "
          f"distribution {dict(sorted({g: maxg.count(g) for g in set(maxg)}.items()))}")
    print("   generation: events per original, mass broken per original mass, mean parent size / original size")
    sz = defaultdict(list)
    osize = {o: float([e for e in v if e["generation"] == "0"][0]["size_m"]) for o, v in per.items()
             if any(e["generation"] == "0" for e in v)}
    for o, v in per.items():
        for e in v:
            if o in osize: sz[int(e["generation"])].append(float(e["size_m"]) / osize[o])
    for g in sorted(bygen):
        s = sz[g]
        print(f"     {g:2d}: {bygen[g][0]/n:6.2f}  {bygen[g][1]/n:6.3f}  {sum(s)/max(len(s),1):.3f}")
    refused = sum(e["cut"] != "1" for e in ev)
    print(f"   refused cuts: {refused}")

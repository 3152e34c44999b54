#!/usr/bin/python3
"""The flat-bottomed hopper of cases/examples/hopper_discharge.yaml, for any orifice and shape,
and the Beverloo study over them.

    /usr/bin/python3 cases/examples/hopper/hopper.py case --shape sphere --ratio 7 > my_hopper.yaml
    /usr/bin/python3 cases/examples/hopper/hopper.py study [--oredem build/apps/oredem] [--out out/hopper]
                                                 [--only sphere:5,sphere:7] [--report-only]

The hopper: a vertical cylinder (radius 1.25 D, so the container is 2.5 orifice diameters across,
the least for which Beverloo's law holds without wall effects) on a flat annular floor with a
round orifice of diameter D in its centre, plugged by a disc wall that is switched off at
t_open. A disc inlet at the top fills it with particles of sieve size d (uniform mass in ln size
between 0.9 d and 1.1 d, so the bed does not crystallize), they settle, the plug goes at t_open
(1 s, or 1.6 s at D/d = 10),
and an outlet below the orifice removes what falls out and records it (discharge.csv).

The study measures, per case:
- the discharge rate W: the slope of the discharged mass against time (least squares) from
  t_open + 0.1 s (the flow established) until 60 % of the bed has left (the head still above
  the orifice, where Beverloo's rate does not depend on it);
- the bulk density rho_b before opening: the particles' mass whose centres lie in a slab of the
  bed from 2 d above the floor to 2 d below the bed's surface (its mass from the particle count
  there and the run's mass per particle) over the slab's volume;
a run whose flow stops for 0.1 s before that (an arch over the orifice) is marked clogged;
and compares W with Beverloo's W_B = C rho_b sqrt(g) (D - k d)^(5/2), C = 0.58, k = 1.5 (and
k = 1.4 beside it), writing results.csv, beverloo.png and RESULTS.md in this folder.
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", ".."))

D_PARTICLE = 0.010   # m, sieve size d
DENSITY = 2500.0     # kg/m3
C_BEVERLOO, K_BEVERLOO = 0.58, 1.5
G = 9.81


def geometry(ratio):
    D = ratio * D_PARTICLE
    Rc = 1.25 * D
    H_bed = 2.5 * D           # fill height
    H_cyl = H_bed + 0.12      # room above the bed for the inlet's stream
    return D, Rc, H_bed, H_cyl


def bed_mass(ratio, shape_volume_factor):
    D, Rc, H_bed, _ = geometry(ratio)
    return 0.60 * math.pi * Rc * Rc * H_bed * DENSITY  # packing ~0.6 (spheres), less for polyhedra


def case_text(shape, ratio):
    D, Rc, H_bed, H_cyl = geometry(ratio)
    d = D_PARTICLE
    mass = bed_mass(ratio, 1.0) * (1.0 if shape == "sphere" else 0.85)
    # The fill must be over and the bed at rest when the plug goes: it took 0.46-0.86 s up to
    # D/d = 7 and 0.84 s (spheres) to 1.2 s (shape #1) at D/d = 10.
    t_open = 1.0 if ratio <= 7 else 1.6
    duration = t_open + 0.9 if ratio <= 6 else t_open + 0.7
    shape_block = ("  grain: { type: sphere }\n" if shape == "sphere"
                   else "  grain: { type: generated, preset: 1, seed: 7 }   # spec shape #1\n")
    return f"""# Hopper discharge: a flat-bottomed cylindrical hopper with a round orifice of D = {D*1e3:.0f} mm,
# {ratio} times the particles' sieve size d = {d*1e3:.0f} mm ({shape}s), filled by an inlet,
# settled, then opened at t = {t_open} s (the plug wall is switched off). Its discharge rate is
# compared with Beverloo's law W = C rho_b sqrt(g) (D - k d)^(5/2) by
# cases/examples/hopper/hopper.py (which wrote this file: `hopper.py case --shape {shape} --ratio {ratio}`).
#
#     oredem run cases/examples/hopper_discharge.yaml     # results in out/hopper_discharge/
#
# In ParaView: particles.xmf coloured by particle_speed_m_per_s, walls.xmf (the plug vanishes
# at t_open). series.csv: outlet_orifice_rate_t_per_h is the discharge rate per output interval,
# mass_balance_residual the ledger (0 to round-off); discharge.csv lists every particle that left.
# The materials are soft (E = 5 MPa) so that the run takes minutes: Beverloo's rate depends on
# geometry and friction, not on stiffness, while the overlaps stay near 1 % of d.
materials:
  grain:
    density: {DENSITY:.0f} kg/m3
    young_modulus: 5e6 Pa
    breakage: unbreakable
  steel:
    density: 7800 kg/m3
    young_modulus: 5e6 Pa
    breakage: unbreakable
pairs:
  - {{ materials: [grain, grain], static_friction: 0.5, dynamic_friction: 0.5, restitution: 0.3 }}
  - {{ materials: [grain, steel], static_friction: 0.5, dynamic_friction: 0.5, restitution: 0.3 }}
  - {{ materials: [steel, steel], static_friction: 0.3, dynamic_friction: 0.3, restitution: 0.3 }}

settings:
  duration: {duration:.2f} s
  output_interval: 0.02 s
  seed: 11

shapes:
{shape_block}
walls:
  mantle:                 # the hopper's side, open at both ends, normals inward
    material: steel
    mesh: {{ type: cylinder, radius: {Rc*1e3:.3f} mm, height: {H_cyl*1e3:.3f} mm, base: [0, 0, 0], segments: 64 }}
  floor:                  # flat bottom with the orifice
    material: steel
    mesh: {{ type: annulus, centre: [0, 0, 0], normal: [0, 0, 1], inner_radius: {0.5*D*1e3:.3f} mm, outer_radius: {Rc*1e3:.3f} mm, segments: 64 }}
  plug:                   # closes the orifice until t_open
    material: steel
    mesh: {{ type: disc, centre: [0, 0, 0], normal: [0, 0, 1], radius: {0.5*D*1e3:.3f} mm, segments: 64 }}
    off_time: {t_open} s

inlets:
  fill:
    area: {{ disc: {{ centre: [0, 0, {(H_cyl-0.005)*1e3:.3f} mm], normal: [0, 0, -1], radius: {(Rc-0.6*d)*1e3:.3f} mm }} }}
    mass_rate: 40 kg/s     # more than the inlet can place: it feeds as fast as there is room
    total_mass: {mass:.4f} kg
    sizes: {{ classes: [[{0.9*d*1e3:.3f} mm, {1.1*d*1e3:.3f} mm, 1]] }}
    shape: grain
    material: grain
    velocity: [0, 0, -1 m/s]
    velocity_spread: 0.1 m/s

outlets:
  orifice:                # everything that falls 3 d below the floor
    half_space: {{ point: [0, 0, {-3*d*1e3:.0f} mm], normal: [0, 0, -1] }}
"""


def run_case(oredem, shape, ratio, out_root):
    name = f"{shape}_{ratio}"
    folder = os.path.join(out_root, name)
    os.makedirs(folder, exist_ok=True)
    case = os.path.join(folder, "case.yaml")
    with open(case, "w") as f:
        f.write(case_text(shape, ratio))
    start = time.time()
    subprocess.run([oredem, "run", case, "--out", folder, "--quiet"], check=True)
    return folder, time.time() - start


def opening_time(folder):
    """The plug's off_time in the run's case file."""
    text = open(os.path.join(folder, "case.yaml")).read()
    plug = text[text.index("  plug:"):]
    return float(plug[plug.index("off_time:") + len("off_time:"):].split()[0])


def measure(folder, ratio):
    """Bulk density, discharge rate and whether the flow clogged; None when the inlet was still
    feeding at the opening (the bed was not yet at rest: no measurement)."""
    import h5py
    import numpy as np
    D, Rc, H_bed, _ = geometry(ratio)
    d = D_PARTICLE
    t_open = opening_time(folder)
    rows = list(csv.DictReader(open(os.path.join(folder, "series.csv"))))
    fed = float(rows[-1]["inlet_fill_fed_kg"])
    filled = min(float(r["time_s"]) for r in rows if float(r["inlet_fill_fed_kg"]) >= fed - 1e-9)
    if filled > t_open - 0.1:
        return None
    before = [r for r in rows if float(r["time_s"]) <= t_open + 1e-9][-1]
    frame = rows.index(before)
    mass = float(before["mass_in_dem_kg"])
    count = float(before["particles"])
    with h5py.File(os.path.join(folder, f"particles_{frame:06d}.h5")) as h:
        x = h["particle_position_m"][:]
    inside = x[(x[:, 2] > 0) & (np.hypot(x[:, 0], x[:, 1]) < Rc)]
    top = np.percentile(inside[:, 2], 99)
    lo, hi = 2 * d, top - 2 * d
    n_slab = np.count_nonzero((inside[:, 2] > lo) & (inside[:, 2] < hi))
    rho_b = n_slab * (mass / count) / (math.pi * Rc * Rc * (hi - lo))
    out = [r for r in csv.DictReader(open(os.path.join(folder, "discharge.csv"))) if r["exit"] == "orifice"]
    t = np.array([float(r["time_s"]) for r in out])
    m = np.cumsum([float(r["mass_kg"]) for r in out])
    window = (t >= t_open + 0.1) & (m <= 0.6 * mass)
    # Clogged: an arch stopped the flow, no particle out for 0.1 s (tens of particle passages of
    # a free flow) before 60 % of the bed left, or till the end of the run.
    after = np.concatenate([t[(t >= t_open) & (m <= 0.6 * mass)], [end_time(folder)]])
    clogged = bool(len(after) < 2 or np.max(np.diff(after)) > 0.1)
    if np.count_nonzero(window) < 10:
        return rho_b, float("nan"), clogged
    slope = np.polyfit(t[window], m[window], 1)[0]
    return rho_b, slope, clogged


def end_time(folder):
    rows = list(csv.DictReader(open(os.path.join(folder, "series.csv"))))
    return float(rows[-1]["time_s"])


def beverloo(rho_b, ratio, k=K_BEVERLOO):
    D = ratio * D_PARTICLE
    return C_BEVERLOO * rho_b * math.sqrt(G) * (D - k * D_PARTICLE) ** 2.5


def study(args):
    cases = [("sphere", 5), ("sphere", 7), ("sphere", 10), ("shape1", 5), ("shape1", 7), ("shape1", 10)]
    if args.only:
        wanted = {tuple((s.split(":")[0], int(s.split(":")[1]))) for s in args.only.split(",")}
        cases = [c for c in cases if c in wanted]
    results = []
    for shape, ratio in cases:
        folder = os.path.join(args.out, f"{shape}_{ratio}")
        wall = float("nan")
        if not args.report_only:
            folder, wall = run_case(args.oredem, shape, ratio, args.out)
        if not os.path.exists(os.path.join(folder, "discharge.csv")):
            continue
        measured = measure(folder, ratio)
        if measured is None:
            print(f"{shape} D/d = {ratio}: the inlet was still feeding 0.1 s before the opening: not measured", flush=True)
            continue
        rho_b, w, clogged = measured
        results.append({"shape": shape, "D_over_d": ratio, "clogged": clogged, "rho_b_kg_per_m3": rho_b, "W_kg_per_s": w,
                        "W_beverloo_k1.5": beverloo(rho_b, ratio), "W_beverloo_k1.4": beverloo(rho_b, ratio, 1.4),
                        "ratio_k1.5": w / beverloo(rho_b, ratio), "ratio_k1.4": w / beverloo(rho_b, ratio, 1.4),
                        "wall_s": wall})
        print(results[-1], flush=True)
    path = os.path.join(HERE, "results.csv")
    old = {}
    if os.path.exists(path):
        for r in csv.DictReader(open(path)):
            old[(r["shape"], int(r["D_over_d"]))] = r
    for r in results:
        key = (r["shape"], r["D_over_d"])
        if math.isnan(r["wall_s"]) and key in old:  # --report-only: the run's own wall time stays
            r["wall_s"] = old[key]["wall_s"]
        old[key] = r
    keys = ["shape", "D_over_d", "clogged", "rho_b_kg_per_m3", "W_kg_per_s", "W_beverloo_k1.5", "W_beverloo_k1.4", "ratio_k1.5",
            "ratio_k1.4", "wall_s"]
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for k in sorted(old):
            w.writerow({c: old[k].get(c, "") for c in keys})
    plot(list(old.values()))


def plot(rows):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for shape, marker in (("sphere", "o"), ("shape1", "s")):
        r = [x for x in rows if x["shape"] == shape]
        if not r:
            continue
        ax.loglog([float(x["W_beverloo_k1.5"]) for x in r], [float(x["W_kg_per_s"]) for x in r], marker,
                  label=f"{shape} (D/d = " + ", ".join(str(x["D_over_d"]) + (" clogged" if str(x.get("clogged")) == "True" else "")
                                                       for x in r) + ")")
    lim = [min(float(x["W_beverloo_k1.5"]) for x in rows) / 1.5, max(float(x["W_beverloo_k1.5"]) for x in rows) * 1.5]
    ax.plot(lim, lim, "k-", lw=1, label="measured = Beverloo (C 0.58, k 1.5)")
    ax.fill_between(lim, [0.85 * v for v in lim], [1.15 * v for v in lim], color="0.85", label="+-15 %")
    ax.set_xlabel("Beverloo's rate C rho_b sqrt(g) (D - k d)^2.5, kg/s")
    ax.set_ylabel("measured discharge rate, kg/s")
    ax.legend(fontsize=8)
    ax.set_title("Hopper discharge against Beverloo's law")
    fig.tight_layout()
    fig.savefig(os.path.join(HERE, "beverloo.png"), dpi=120)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("case")
    c.add_argument("--shape", choices=["sphere", "shape1"], default="sphere")
    c.add_argument("--ratio", type=int, default=7)
    s = sub.add_parser("study")
    s.add_argument("--oredem", default=os.path.join(ROOT, "build", "apps", "oredem"))
    s.add_argument("--out", default=os.path.join(ROOT, "out", "hopper"))
    s.add_argument("--only", default="")
    s.add_argument("--report-only", action="store_true")
    a = p.parse_args()
    if a.cmd == "case":
        sys.stdout.write(case_text(a.shape, a.ratio))
    else:
        study(a)


if __name__ == "__main__":
    main()

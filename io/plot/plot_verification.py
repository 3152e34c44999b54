#!/usr/bin/env python3
"""Plot of a breakage verification run (cases/verification/driver/Verification.hpp): the simulated
points on the analytical curve, written next to the CSV as verification.png.

usage: plot_verification.py DIR/verification.csv TYPE [TITLE]
  TYPE: single_impact | drop_weight | repeated_impacts  (columns energy_J_per_kg, n_particles,
        simulated, analytical[, band_low, band_high]; the 99% band is drawn as error bars; single
        impact and repeated impacts also analytical_rigid, rigid_band_low, rigid_band_high: the model
        at the rigid-body share of E each particle stores, drawn dashed with its band)
        drop_weight_fragmentation  (columns energy_J_per_kg, n_particles, t10, t4, t2,
        t10_model, t4_model, t2_model[, t10_se, t4_se, t2_se]; the standard errors over the
        broken originals are drawn as error bars of 2 se)
Repeated impacts: one row per drop, in order; the x axis is the drop number.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def number(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    path, kind = sys.argv[1], sys.argv[2]
    title = sys.argv[3] if len(sys.argv) > 3 else ""
    with open(path, newline="") as f:
        rows = [{k: number(v) for k, v in r.items()} for r in csv.DictReader(f)]
    if not rows:
        sys.exit("plot_verification.py: no rows in " + path)
    # The analytical curve on a fine grid, when the run wrote it (not for repeated impacts).
    curve_path = os.path.join(os.path.dirname(os.path.abspath(path)), "verification_curve.csv")
    curve = None
    if kind != "repeated_impacts" and os.path.exists(curve_path):
        with open(curve_path, newline="") as f:
            curve = [{k: number(v) for k, v in r.items()} for r in csv.DictReader(f)]
    fig, ax = plt.subplots(figsize=(7, 5))
    e = [r["energy_J_per_kg"] for r in rows]
    if kind == "drop_weight_fragmentation":
        for name, colour in (("t10", "C0"), ("t4", "C1"), ("t2", "C2")):
            src = curve if curve else rows
            ax.plot([r["energy_J_per_kg"] for r in src], [r[name + "_model"] for r in src], "-", color=colour,
                    label=name + " model (UFRJ)")
            if name + "_se" in rows[0]:
                se = [2 * r[name + "_se"] if not math.isnan(r[name + "_se"]) else 0 for r in rows]
                ax.errorbar(e, [r[name] for r in rows], yerr=se, fmt="o", color=colour, capsize=3,
                            label=name + " simulated (+-2 se)")
            else:
                ax.plot(e, [r[name] for r in rows], "o", color=colour, label=name + " simulated")
        ax.set_xscale("log")
        ax.set_xlabel("specific impact energy (J/kg)")
        ax.set_ylabel("percent passing d/n (%)")
        ax.set_ylim(0, 100)
    else:
        if kind == "repeated_impacts":
            x = list(range(1, len(rows) + 1))
            ax.set_xlabel("impact number (%.4g J/kg each)" % e[0])
            ax.set_ylabel("cumulative fraction broken")
        else:
            x = e
            ax.set_xscale("log")
            ax.set_xlabel("specific impact energy (J/kg)")
            ax.set_ylabel("fraction broken")
        if curve:
            ax.plot([r["energy_J_per_kg"] for r in curve], [r["analytical"] for r in curve], "-", color="C0",
                    label="analytical (Tavares)")
        else:
            ax.plot(x, [r["analytical"] for r in rows], "-", color="C0", label="analytical (Tavares)")
        if "analytical_rigid" in rows[0]:
            # The same particles as rigid bodies, each impact at the share of E it stores.
            if curve and "analytical_rigid" in curve[0]:
                ax.plot([r["energy_J_per_kg"] for r in curve], [r["analytical_rigid"] for r in curve], "--",
                        color="C2", label="analytical at the rigid-body energy share")
            else:
                ax.plot(x, [r["analytical_rigid"] for r in rows], "--", color="C2",
                        label="analytical at the rigid-body energy share")
            lo = [r["analytical_rigid"] - r["rigid_band_low"] for r in rows]
            hi = [r["rigid_band_high"] - r["analytical_rigid"] for r in rows]
            ax.errorbar(x, [r["analytical_rigid"] for r in rows], yerr=[lo, hi], fmt="+", color="C2", alpha=0.6,
                        capsize=3, label="99% band of the rigid-body curve")
        if "band_low" in rows[0]:
            lo = [r["analytical"] - r["band_low"] for r in rows]
            hi = [r["band_high"] - r["analytical"] for r in rows]
            ax.errorbar(x, [r["analytical"] for r in rows], yerr=[lo, hi], fmt="none", ecolor="C0", alpha=0.4,
                        capsize=3, label="99% binomial band (Bonferroni)")
        ax.plot(x, [r["simulated"] for r in rows], "o", color="C3",
                label="DEM (%d particles per point)" % int(rows[0]["n_particles"]))
        ax.plot(x, [r["analytical"] for r in rows], "x", color="C0", label="analytical at the points")
        ax.set_ylim(0, 1)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    out = os.path.join(os.path.dirname(os.path.abspath(path)), "verification.png")
    fig.savefig(out, dpi=120)
    print("  wrote " + out)


if __name__ == "__main__":
    main()

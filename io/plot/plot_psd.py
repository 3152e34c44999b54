#!/usr/bin/env python3
"""Plots a size distribution written by oredem (io/SizeDistribution.hpp) as a PNG.

usage: plot_psd.py CSV PNG [TITLE]
CSV has the header `sieve_mm,all,<material>,...,<material>/<group>,...` and one row per sieve
(cumulative percent of mass passing; an empty cell is a column without mass). When the companion
file CSV_mass.csv (`column,total_mass_kg,count`) is beside it, the legend shows each column's mass.
Draws cumulative passing (%) against the sieve size on a log axis: `all` in black, the materials
in solid lines, the (material, group) columns in the material's colour, one dash style per group. Needs matplotlib (Debian: python3-matplotlib).
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import ticker  # noqa: E402

GROUP_STYLES = ["--", ":", "-.", (0, (5, 1, 1, 1)), (0, (1, 3)), (0, (8, 2))]
GROUP_MARKERS = [".", "x", "+", "v", "^", "d"]


def read_columns(path):
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r]
    if not rows:
        sys.exit(f"plot_psd.py: {path} is empty")
    header, body = rows[0], rows[1:]
    if not header or header[0] != "sieve_mm":
        sys.exit(f"plot_psd.py: {path}: the first column must be sieve_mm")
    cols = {name: [float(r[i]) if r[i].strip() else math.nan for r in body] for i, name in enumerate(header)}
    return header, cols


def read_masses(csv_path):
    stem, ext = os.path.splitext(csv_path)
    path = stem + "_mass" + (ext or ".csv")
    masses = {}
    if os.path.exists(path):
        with open(path, newline="") as f:
            for row in csv.DictReader(f):
                masses[row["column"]] = (float(row["total_mass_kg"]), int(row["count"]))
    return masses


def label(name, masses):
    if name not in masses:
        return name
    mass, count = masses[name]
    return f"{name} ({mass:.4g} kg, {count})"


def main():
    if len(sys.argv) < 3:
        sys.exit("usage: plot_psd.py CSV PNG [TITLE]")
    csv_path, png = sys.argv[1], sys.argv[2]
    title = sys.argv[3] if len(sys.argv) > 3 else ""
    header, cols = read_columns(csv_path)
    masses = read_masses(csv_path)
    x = cols["sieve_mm"]

    fig, ax = plt.subplots(figsize=(7, 4.6))
    materials = [n for n in header[1:] if n != "all" and "/" not in n]
    groups = [n for n in header[1:] if "/" in n]
    colour = {m: f"C{i % 10}" for i, m in enumerate(materials)}
    group_index = {}
    for name in groups:
        material, group = name.split("/", 1)
        k = group_index.setdefault(group, len(group_index))
        ax.semilogx(x, cols[name], linestyle=GROUP_STYLES[k % len(GROUP_STYLES)],
                    marker=GROUP_MARKERS[k % len(GROUP_MARKERS)], color=colour.get(material, "grey"),
                    alpha=0.75, lw=1, label=label(name, masses))
    for name in materials:
        ax.semilogx(x, cols[name], "-", marker="o", ms=3, color=colour[name], lw=1.5, label=label(name, masses))
    if "all" in cols:
        ax.semilogx(x, cols["all"], "-", marker="s", ms=3, color="black", lw=2, label=label("all", masses))
    ax.set_xlabel("sieve size, square hole (mm)")
    ax.set_ylabel("cumulative mass passing (%)")
    ax.set_ylim(0, 100.5)
    ax.xaxis.set_major_formatter(ticker.FuncFormatter(lambda v, _: f"{v:g}"))
    if len(x) <= 14:  # few sieves: a tick on each
        ax.xaxis.set_minor_locator(ticker.NullLocator())
        ax.set_xticks(x)
        ax.set_xticklabels([f"{v:.3g}" for v in x], fontsize=8)
    ax.set_title(f"Size distribution {title}".strip(), fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    n = len(header) - 1
    if n <= 12:
        ax.legend(fontsize=7, loc="upper left")
    else:
        ax.legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.01, 1.0), ncol=1 + n // 30)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)
    print(f"wrote {png}")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Plots the CSV files written by `oredem model` into PNG files beside them.

usage: plot_model.py DIR [TITLE]
Reads DIR/breakage_probability.csv, DIR/t_values.csv, DIR/repeated_impacts.csv and
DIR/primary_progeny.csv; writes DIR/<same name>.png. Needs matplotlib (Debian: python3-matplotlib).
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    cols = {name: [float(r[i]) for r in body] for i, name in enumerate(header)}
    return header, cols


def save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"wrote {path}")


def main():
    if len(sys.argv) < 2:
        sys.exit("usage: plot_model.py DIR [TITLE]")
    out = sys.argv[1]
    title = sys.argv[2] if len(sys.argv) > 2 else ""

    _, p = read_csv(os.path.join(out, "breakage_probability.csv"))
    fig, ax = plt.subplots(figsize=(6, 4.2))
    ax.semilogx(p["energy_J_per_kg"], [100 * v for v in p["probability"]], "-", color="C0")
    ax.set_xlabel("specific impact energy (J/kg)")
    ax.set_ylabel("breakage probability (%)")
    ax.set_title(f"Breakage probability P0 (3.7-3.9) {title}", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    save(fig, os.path.join(out, "breakage_probability.png"))

    header, t = read_csv(os.path.join(out, "t_values.csv"))
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for name in header[1:]:
        ax.semilogx(t["energy_J_per_kg"], t[name], "-", label=name)
    ax.set_xlabel("specific impact energy (J/kg)")
    ax.set_ylabel("t_n (% passing d/n)")
    ax.set_title(f"Progeny of broken particles, UFRJ form (3.23-3.26) {title}", fontsize=10)
    ax.legend(fontsize=8, ncol=2)
    ax.grid(True, which="both", alpha=0.3)
    save(fig, os.path.join(out, "t_values.png"))

    _, r = read_csv(os.path.join(out, "repeated_impacts.csv"))
    fig, ax = plt.subplots(figsize=(6, 4.2))
    ax.plot(r["impact"], [100 * v for v in r["cumulative_broken"]], "o-", color="C3")
    ax.set_xlabel("impact number")
    ax.set_ylabel("cumulative broken (%)")
    ax.set_title(f"Repeated impacts with damage (3.19-3.20) {title}", fontsize=10)
    ax.set_ylim(0, 100)
    ax.grid(True, alpha=0.3)
    save(fig, os.path.join(out, "repeated_impacts.png"))

    header, g = read_csv(os.path.join(out, "primary_progeny.csv"))
    fig, ax = plt.subplots(figsize=(6, 4.2))
    ax.semilogx(g["size_mm"], g["cumulative_passing_percent"], "o-", label="primary progeny (truncated at r_b d)")
    if "t_series_percent" in g:
        ax.semilogx(g["size_mm"], g["t_series_percent"], "s--", alpha=0.6, label="t-series (3.26), untruncated")
    ax.set_xlabel("size (mm)")
    ax.set_ylabel("cumulative passing (%)")
    ax.set_title(f"Primary progeny (3.44) {title}", fontsize=10)
    ax.set_ylim(0, 100)
    ax.legend(fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    save(fig, os.path.join(out, "primary_progeny.png"))


if __name__ == "__main__":
    main()

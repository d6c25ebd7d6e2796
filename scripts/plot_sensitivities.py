#!/usr/bin/python3
"""Tornado charts of the sensitivities of a ccflutter result file (docs/SENSITIVITIES.md).

For each case holding /cases/<id>/sensitivities (config key analysis.sensitivities), one PNG with
one panel per event quantity (mode and quantity: a crossing speed, the least damping, where it
is, the required structural damping) and one bar per parameter: the normalised sensitivity
theta/y dy/dtheta, the percent change of the quantity per percent change of the parameter,
sorted by size. A parameter whose value is 0 (wing.sweep: 0) has no normalised form; it is drawn
as (1/y) dy/dtheta, the relative change per one config unit of the parameter, and labelled so.
Rows whose derivative is not defined (status other than ok: repeated roots, table grid lines,
...) are left out of the chart and listed in the CSV with their status.

Also writes one CSV per case with every row (the numbers the chart draws, column `plotted`).

Usage:
    /usr/bin/python3 scripts/plot_sensitivities.py RESULT.h5 [-o DIR] [--case ID ...]
        [--quantity NAME ...] [--mode LABEL ...]
Exit status: 0 success, 2 the input is not a result file with sensitivities, 3 cannot write.
"""

import argparse
import csv
import math
import os
import pathlib
import sys

try:
    import h5py
    import numpy as np
except ImportError:  # pragma: no cover
    h5py = None


def text(x):
    return x.decode() if isinstance(x, bytes) else str(x)


def read_rows(group):
    """The sensitivities table of one case group as a list of dicts (empty when absent)."""
    if "sensitivities" not in group:
        return []
    data = group["sensitivities"][()]
    names = data.dtype.names
    rows = []
    for rec in data:
        row = {}
        for n in names:
            v = rec[n]
            row[n] = text(v) if isinstance(v, (bytes, str)) else float(v)
        rows.append(row)
    return rows


def plotted_value(row):
    """(value, label suffix) drawn for a row: normalised, or per unit where theta = 0."""
    if row["status"] != "ok" or not math.isfinite(row["value"]):
        return None, ""
    if math.isfinite(row["normalised"]):
        return row["normalised"], ""
    y = row["quantity_value"]
    if y != 0 and math.isfinite(y):
        units = row.get("parameter_units", "") or "config unit"
        return row["value"] / y, f" (per 1 {units})"
    return None, ""


def panels(rows, quantities, modes):
    """Ordered {(mode, quantity): [(parameter label, value)]} of the rows to draw."""
    out = {}
    for r in rows:
        if quantities and r["quantity"] not in quantities:
            continue
        if modes and r["mode"] not in modes:
            continue
        v, suffix = plotted_value(r)
        if v is None:
            continue
        out.setdefault((r["mode"], r["quantity"]), []).append((r["parameter"] + suffix, v))
    # Panels whose bars are all zero (a crossing fixed at the sweep start) say nothing.
    return {k: sorted(b, key=lambda x: abs(x[1])) for k, b in out.items()
            if any(v != 0 for _, v in b)}


def write_csv(path, rows):
    fields = ["mode", "quantity", "event_velocity", "quantity_value", "parameter",
              "parameter_value", "parameter_units", "value", "value_units", "normalised",
              "plotted", "status"]
    tmp = path.with_suffix(".csv.tmp")
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(fields)
        for r in rows:
            v, _ = plotted_value(r)
            w.writerow([r.get(k, "") if k != "plotted" else ("" if v is None else repr(v))
                        for k in fields])
    os.replace(tmp, path)


def draw(path, case_id, groups):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    n = len(groups)
    cols = 2 if n > 1 else 1
    nrows = math.ceil(n / cols)
    fig, axes = plt.subplots(nrows, cols, figsize=(6.5 * cols, 0.45 * 7 * nrows + 1), squeeze=False)
    for ax, ((mode, quantity), bars) in zip(axes.flat, groups.items()):
        labels = [b[0] for b in bars]
        values = [b[1] for b in bars]
        colors = ["tab:red" if v < 0 else "tab:blue" for v in values]
        ax.barh(range(len(values)), values, color=colors)
        ax.set_yticks(range(len(values)))
        ax.set_yticklabels(labels, fontsize=8)
        ax.axvline(0, color="k", lw=0.8)
        ax.set_title(f"{mode} {quantity}", fontsize=9)
        ax.set_xlabel("normalised sensitivity  (theta/y) dy/dtheta  [1]", fontsize=8)
        ax.tick_params(axis="x", labelsize=8)
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    fig.suptitle(f"case {case_id}: sensitivities (red: the quantity falls as the parameter grows)",
                 fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    tmp = path.with_suffix(".tmp.png")
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, path)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("result", help="ccflutter result file (.h5)")
    ap.add_argument("-o", "--output-dir", default=None, help="directory (default: next to the file)")
    ap.add_argument("--case", action="append", default=[], help="case id (repeatable; default all)")
    ap.add_argument("--quantity", action="append", default=[],
                    help="quantity to draw (flutter_onset, flutter_recovery, divergence_onset, "
                         "divergence_recovery, least_damping, least_damping_velocity, "
                         "required_structural_damping; repeatable; default all)")
    ap.add_argument("--mode", action="append", default=[], help="mode label (repeatable)")
    a = ap.parse_args(argv)
    if h5py is None:
        print("error: h5py and numpy are needed: run with /usr/bin/python3", file=sys.stderr)
        return 2
    src = pathlib.Path(a.result)
    try:
        f = h5py.File(src, "r")
    except OSError as e:
        print(f"error: {src}: not a readable HDF5 file ({e})", file=sys.stderr)
        return 2
    out_dir = pathlib.Path(a.output_dir) if a.output_dir else src.parent
    written = 0
    with f:
        if "cases" not in f:
            print(f"error: {src}: no /cases group: not a ccflutter result file", file=sys.stderr)
            return 2
        for name in f["cases"]:
            g = f["cases"][name]
            cid = text(g.attrs.get("id", name))
            if a.case and cid not in a.case:
                continue
            rows = read_rows(g)
            if not rows:
                continue
            try:
                out_dir.mkdir(parents=True, exist_ok=True)
                stem = out_dir / f"{src.stem}_{cid}_sensitivities"
                write_csv(stem.with_suffix(".csv"), rows)
                groups = panels(rows, a.quantity, a.mode)
                if groups:
                    draw(stem.with_suffix(".png"), cid, groups)
                    print(stem.with_suffix(".png"))
                print(stem.with_suffix(".csv"))
            except OSError as e:
                print(f"error: cannot write in {out_dir}: {e}", file=sys.stderr)
                return 3
            written += 1
    if written == 0:
        print(f"error: {src}: no case holds sensitivities (set analysis.sensitivities)",
              file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())

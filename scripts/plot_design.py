#!/usr/bin/python3
"""Design-space plots of a ccflutter study, drawn from its outcome tables alone.

Reads the tables under /study/outcomes of a result file (docs/OUTCOMES.md: modes, cases, events,
and the design tables tasks/search/refine of search and refine studies). Every PNG gets a CSV of
the same name beside it with one row per plotted point and the case id it comes from
(case_id; for search results the id of the case evaluated at the critical value).

    trend     an outcome against one swept parameter, one line per value of another (--by)
    map       a filled map of an outcome over two swept parameters, the contour where it meets
              --limit (a number, or a column such as structural_damping) and the stable side
              shaded (--stable below|above; default: below for damping outcomes, above for speeds)
    search    the critical values of a search study against a swept parameter (one line per
              value of --by); "not bracketed" tasks drawn as open markers at the edge
    boundary  onset and recovery speeds of every mode against the swept parameter (the events
              table), the changes a refine study located drawn as bands of their width
    envelope  the flutter boundary against altitude in EAS, TAS and Mach (matched point: every
              case is one ISA altitude), with an optional limit line (--limit-eas V, e.g. 1.15 V_D)
    auto      whichever of the above the study suits (used by make paper)

Speeds are TAS or EAS (--speed eas) in the study's units (ft/s or m/s). An onset that does not
occur in the airspeed range ("no onset up to V_max") is drawn at velocity_max with an open marker.

Usage:
    /usr/bin/python3 scripts/plot_design.py KIND RESULT.h5 -o OUT.png [options]
    /usr/bin/python3 scripts/plot_design.py auto RESULT.h5 [...] -o DIR
Exit status: 0 on success, 2 if an input cannot be read or an option names no column.
"""

import argparse
import csv
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

try:
    import h5py
except ImportError:  # pragma: no cover
    h5py = None


class UsageError(Exception):
    """Bad input or option: exit status 2."""


# ---------------------------------------------------------------------------------- reading


class Table:
    """One outcome table: columns (numpy arrays; texts as str), units and attributes."""

    def __init__(self, name, columns, units, kinds, attributes):
        self.name = name
        self.columns = columns
        self.units = units
        self.kinds = kinds
        self.attributes = attributes

    def __len__(self):
        return len(next(iter(self.columns.values()))) if self.columns else 0

    def __getitem__(self, name):
        if name not in self.columns:
            raise UsageError(f"no column '{name}' in the {self.name} table; columns: "
                             + ", ".join(self.columns))
        return self.columns[name]

    def has(self, name):
        return name in self.columns

    def unit(self, name):
        return self.units.get(name, "")

    def numeric(self, name):
        return self.kinds.get(name) in ("number", "integer")

    def where(self, mask):
        return Table(self.name, {k: v[mask] for k, v in self.columns.items()}, self.units,
                     self.kinds, self.attributes)


def _text(values):
    if h5py is not None and isinstance(values, h5py.Empty):  # an empty string-array attribute
        return []
    if isinstance(values, (bytes, str)):
        values = [values]
    return [v.decode() if isinstance(v, bytes) else str(v) for v in values]


def read_tables(path):
    """{name: Table} of /study/outcomes in path."""
    if h5py is None:
        raise UsageError("python3-h5py is not installed")
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise UsageError(f"{path}: cannot read as HDF5: {e}") from e
    with f:
        if "study/outcomes" not in f:
            raise UsageError(f"{path}: no /study/outcomes (written by ccflutter run or merge since "
                             "the outcome tables exist; rerun or merge the study)")
        group = f["study/outcomes"]
        tables = {}
        for name in _text(group.attrs["tables"]):
            d = group[name]
            names = _text(d.attrs["column_names"])
            units = dict(zip(names, _text(d.attrs["column_units"])))
            kinds = dict(zip(names, _text(d.attrs["column_kinds"])))
            attributes = dict(zip(_text(d.attrs.get("attribute_keys", [])),
                                  _text(d.attrs.get("attribute_values", []))))
            data = d[()]
            columns = {}
            for n in names:
                values = data[n] if len(data) else np.array([])
                columns[n] = (np.array(_text(values), dtype=object) if kinds[n] == "text"
                              else np.asarray(values, dtype=float))
            tables[name] = Table(name, columns, units, kinds, attributes)
        study = f.attrs.get("study_name", pathlib.Path(path).stem)
        study = study.decode() if isinstance(study, bytes) else str(study)
        swept = _text(f["study"].attrs.get("swept_keys", []))
    return study, swept, tables


SELECT = []  # (key, value text) pairs of --select, applied to every table read


def select_rows(t):
    """The rows of t whose swept parameters have the --select values."""
    for key, value in SELECT:
        column = t[key]
        if t.numeric(key):
            try:
                mask = np.isclose(np.asarray(column, dtype=float), float(value), rtol=1e-12, atol=0)
            except ValueError as e:
                raise UsageError(f"--select {key}={value}: {key} is numeric") from e
        else:
            mask = column == value
        t = t.where(mask)
    return t


def pick_table(tables, outcome, mode):
    """The table holding `outcome`: modes (when a mode is given, rows of it), else cases."""
    if mode:
        t = tables["modes"]
        t = t.where(t["mode"] == mode)
        if not len(t):
            raise UsageError(f"no rows of mode '{mode}' in the modes table")
    else:
        t = tables["cases"]
    t["case_id"]
    t[outcome]
    t = select_rows(t)
    if not len(t):
        raise UsageError("no rows left after --select")
    return t


def is_speed(table, column):
    return table.unit(column) in ("ft/s", "m/s", "ft/s|m/s")


def is_onset(column):
    return any(column.startswith(p) for p in ("flutter_onset_", "divergence_onset_",
                                              "first_instability_", "first_flutter_",
                                              "first_divergence_")) and \
        not column.endswith(("_frequency", "_at_sweep_start"))


# Units of common swept config keys (docs/CONFIG.md), US and SI.
KEY_UNITS = {
    "wing.sweep": ("deg", "deg"), "flight.alpha": ("deg", "deg"),
    "flight.altitude": ("ft", "m"), "fuselage.pitch_inertia": ("slug ft^2", "kg m^2"),
    "fuselage.mass": ("slug", "kg"), "wing.EI": ("lbf ft^2", "N m^2"),
    "wing.GJ": ("lbf ft^2", "N m^2"), "wing.root_offset": ("ft", "m"), "tail.arm": ("ft", "m"),
    "tail.area": ("ft^2", "m^2"), "wing.semispan": ("ft", "m"), "wing.chord": ("ft", "m"),
    "section.omega_h": ("rad/s", "rad/s"), "section.omega_theta": ("rad/s", "rad/s"),
}


def label_of(table, column):
    unit = table.unit(column)
    if unit == "config" and column in KEY_UNITS:
        systems = set(table["unit_system"]) if table.has("unit_system") else {"US"}
        unit = KEY_UNITS[column][1 if systems == {"SI"} else 0] if len(systems) <= 1 else ""
    return f"{column} [{unit}]" if unit and unit not in ("1", "config") else column


def values_with_missing(table, tables, outcome):
    """Outcome values; a missing onset (no onset up to V_max) at velocity_max of its case (EAS
    scaled for an _eas outcome), flagged in the second array."""
    y = np.array(table[outcome], dtype=float)
    missing = np.isnan(y)
    if is_onset(outcome) and missing.any() and outcome.endswith(("_tas", "_eas")):
        cases = tables["cases"]
        unit = cases.unit("velocity_max")
        vmax = dict(zip(cases["case_id"], cases["velocity_max"]))
        sigma = dict(zip(cases["case_id"], cases["density"] / _sea_level_density(unit)))
        for i in np.where(missing)[0]:
            cid = table["case_id"][i]
            y[i] = vmax.get(cid, np.nan) * (np.sqrt(sigma.get(cid, np.nan))
                                            if outcome.endswith("_eas") else 1.0)
    return y, missing


def write_csv(png, header, rows):
    path = pathlib.Path(png).with_suffix(".csv")
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)
    return path


def finish(fig, png, title):
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    plt.close(fig)
    print(png)


def numeric_key(table, key):
    if not table.has(key) or not table.numeric(key):
        raise UsageError(f"'{key}' is not a numeric swept parameter of the {table.name} table")
    return np.asarray(table[key], dtype=float)


# ---------------------------------------------------------------------------------- plots


def plot_trend(study, swept, tables, args):
    t = pick_table(tables, args.outcome, args.mode)
    x = numeric_key(t, args.x)
    y, missing = values_with_missing(t, tables, args.outcome)
    groups = [None] if not args.by else sorted(set(t[args.by]), key=_sort_key)
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    rows = []
    for g in groups:
        sel = np.ones(len(t), bool) if g is None else (t[args.by] == g)
        order = np.argsort(x[sel], kind="stable")
        xs, ys, ms = x[sel][order], y[sel][order], missing[sel][order]
        ids = t["case_id"][sel][order]
        label = None if g is None else f"{args.by} = {_fmt(g)}"
        line, = ax.plot(xs, np.where(ms, np.nan, ys), "-o", ms=3.5, label=label)
        if ms.any():
            ax.plot(xs[ms], ys[ms], "o", mfc="none", color=line.get_color(), ms=5)
        for xi, yi, mi, cid in zip(xs, ys, ms, ids):
            rows.append([xi, "" if g is None else g, "" if mi else yi, int(mi), cid])
    if args.limit is not None:
        ax.axhline(float(args.limit), color="k", ls="--", lw=1, label=f"limit {args.limit}")
    ax.set_xlabel(label_of(t, args.x))
    ax.set_ylabel(label_of(t, args.outcome) + (f" ({args.mode})" if args.mode else ""))
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[1]:
        ax.legend(fontsize=8)
    finish(fig, args.output, f"{study}: {args.outcome}" + (f" of {args.mode}" if args.mode else ""))
    write_csv(args.output, [args.x, args.by or "", args.outcome, "no_event_in_range", "case_id"],
              rows)


def plot_map(study, swept, tables, args):
    t = pick_table(tables, args.outcome, args.mode)
    x, y = numeric_key(t, args.x), numeric_key(t, args.y)
    z, missing = values_with_missing(t, tables, args.outcome)
    if args.limit is None:
        raise UsageError("map needs --limit (a number or a column, e.g. structural_damping)")
    try:
        limit = np.full(len(t), float(args.limit))
        limit_text = args.limit
    except ValueError:
        limit = np.asarray(t[args.limit], dtype=float)
        limit_text = args.limit
    stable_below = args.stable == "below" if args.stable else not is_speed(t, args.outcome)
    pairs = list(zip(x, y))
    if len(set(pairs)) != len(pairs):
        others = [k for k in swept if k not in (args.x, args.y) and t.has(k) and len(set(t[k])) > 1]
        raise UsageError(f"cases repeat at the same ({args.x}, {args.y}): the study also varies "
                         f"{', '.join(others) or 'another parameter'}; pick one with --select KEY=VALUE")
    margin = (limit - z) if stable_below else (z - limit)  # > 0 on the stable side
    xs, ys = np.unique(x), np.unique(y)
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    ok = np.isfinite(z)
    if len(xs) * len(ys) == len(t) and len(xs) > 1 and len(ys) > 1:
        grid = np.full((len(ys), len(xs)), np.nan)
        mgrid = np.full((len(ys), len(xs)), np.nan)
        for xi, yi, zi, mi in zip(x, y, z, margin):
            grid[np.searchsorted(ys, yi), np.searchsorted(xs, xi)] = zi
            mgrid[np.searchsorted(ys, yi), np.searchsorted(xs, xi)] = mi
        cf = ax.contourf(xs, ys, grid, levels=14, cmap="viridis")
        if np.nanmin(mgrid) < 0 < np.nanmax(mgrid):
            ax.contour(xs, ys, mgrid, levels=[0], colors="r", linewidths=2)
        ax.contourf(xs, ys, mgrid, levels=[0, np.inf], colors="none", hatches=["//"])
    elif ok.sum() >= 3:
        cf = ax.tricontourf(x[ok], y[ok], z[ok], levels=14, cmap="viridis")
        if np.nanmin(margin) < 0 < np.nanmax(margin):
            ax.tricontour(x[ok], y[ok], margin[ok], levels=[0], colors="r", linewidths=2)
        ax.tricontourf(x[ok], y[ok], margin[ok], levels=[0, np.inf], colors="none", hatches=["//"])
    else:
        raise UsageError("map needs at least three cases with a value")
    fig.colorbar(cf, ax=ax, label=label_of(t, args.outcome))
    ax.scatter(x[~missing], y[~missing], s=10, c="k", label="case", clip_on=False, zorder=3)
    if missing.any():
        ax.scatter(x[missing], y[missing], s=16, facecolors="none", edgecolors="k",
                   label="no event up to V_max", clip_on=False, zorder=3)
    ax.plot([], [], color="r", lw=2, label=f"{args.outcome} = {limit_text}")
    ax.fill_between([], [], [], facecolor="none", hatch="//", label="stable side")
    ax.set_xlabel(label_of(t, args.x))
    ax.set_ylabel(label_of(t, args.y))
    ax.legend(fontsize=7, loc="best")
    finish(fig, args.output, f"{study}: {args.outcome}" + (f" of {args.mode}" if args.mode else "")
           + f", stable where {'below' if stable_below else 'above'} {limit_text}")
    write_csv(args.output, [args.x, args.y, args.outcome, "limit", "stable", "case_id"],
              [[a, b, "" if np.isnan(c) else c, d, int(m > 0), cid]
               for a, b, c, d, m, cid in zip(x, y, z, limit, margin, t["case_id"])])


def plot_search(study, swept, tables, args):
    """Left: the outcome at every evaluation of each task against the searched parameter, the
    target and the critical values; right (when the tasks differ in a numeric parameter): the
    critical value against it, one line per value of --by."""
    if "search" not in tables:
        raise UsageError("not a search study (no search table)")
    s = tables["search"]
    a = s.attributes
    parameter, outcome, mode = a["parameter"], a["outcome"], a.get("mode", "")
    target = float(a["target"])
    stride = int(a["max_evaluations"])
    t = pick_table(tables, outcome, mode)
    task_of_case = np.floor(np.asarray(t["case_index"]) / stride).astype(int)
    others = [k for k in s.columns if s.unit(k) == "config"]
    xkey = args.x or next((k for k in others if s.numeric(k) and len(set(s[k])) > 1), None)
    by = args.by or next((k for k in others if k != xkey and len(set(s[k])) > 1), None)
    fig, axes = plt.subplots(1, 2 if xkey else 1, figsize=(11 if xkey else 6.4, 4.4),
                             squeeze=False)
    ax = axes[0][0]
    rows = []
    tasks = sorted(set(int(v) for v in s["task"]))
    for j, task in enumerate(tasks):
        sel = task_of_case == task
        p = np.asarray(t[parameter], dtype=float)[sel]
        y = np.asarray(t[outcome], dtype=float)[sel]
        order = np.argsort(p)
        color = f"C{j % 10}"
        task_id = s["task_id"][s["task"] == task][0]
        ax.plot(p[order], y[order], "-", color=color, lw=0.8, alpha=0.7)
        scan = int(a["scan"])
        k = np.arange(sel.sum())
        ax.plot(p[k < scan], y[k < scan], "o", color=color, ms=4,
                label=task_id if len(tasks) <= 8 else None)
        ax.plot(p[k >= scan], y[k >= scan], "x", color=color, ms=5)
        for cid, pi, yi in zip(t["case_id"][sel], p, y):
            rows.append([task, task_id, pi, yi, "", "", cid])
        for i in np.where(s["task"] == task)[0]:
            if np.isfinite(s["critical_value"][i]):
                ax.axvline(s["critical_value"][i], color=color, ls=":", lw=1)
                rows.append([task, task_id, s["critical_value"][i], target, s["status"][i],
                             int(s["root"][i]), s["critical_case_id"][i]])
            else:
                rows.append([task, task_id, "", "", s["status"][i], 0, ""])
    ax.axhline(target, color="k", ls="--", lw=1, label=f"target {target:g}")
    ax.plot([], [], "x", color="0.3", label="root-finder evaluation")
    if a.get("scale") == "log":
        ax.set_xscale("log")
    ax.set_xlabel(label_of(t, parameter))
    ax.set_ylabel(label_of(t, outcome) + (f" ({mode})" if mode else ""))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    if len(tasks) == 1:
        i = 0
        ax.set_title(f"critical {parameter} = {_fmt(s['critical_value'][i])} ({s['status'][i]}), "
                     f"{int(s['evaluations'][i])} cases", fontsize=8)
    if xkey:
        ax2 = axes[0][1]
        x = np.asarray(s[xkey], dtype=float)
        groups = [None] if by is None else sorted(set(s[by]), key=_sort_key)
        for g in groups:
            sel = np.ones(len(s), bool) if g is None else (s[by] == g)
            for root in sorted(set(s["root"][sel])):
                rs = sel & (s["root"] == root) & np.isfinite(s["critical_value"])
                order = np.argsort(x[rs], kind="stable")
                label = f"{by} = {_fmt(g)}" if g is not None else None
                if label and root > 1:
                    label += f" (root {int(root)})"
                ax2.plot(x[rs][order], s["critical_value"][rs][order], "-o", ms=4, label=label)
            nb = sel & (s["status"] == "not_bracketed")
            if nb.any():
                ax2.plot(x[nb], np.full(nb.sum(), float(a["range_high"])), "x", color="k",
                         label="not bracketed (at range end)" if g == groups[0] else None)
        ax2.set_xlabel(label_of(t, xkey))
        ax2.set_ylabel("critical " + label_of(t, parameter))
        ax2.grid(alpha=0.3)
        if ax2.get_legend_handles_labels()[1]:
            ax2.legend(fontsize=7)
    finish(fig, args.output, f"{study}: {parameter} where {outcome}"
           + (f" of {mode}" if mode else "") + f" = {target:g}")
    write_csv(args.output, ["task", "task_id", parameter, outcome, "status", "root", "case_id"],
              rows)


def plot_boundary(study, swept, tables, args):
    e = select_rows(tables["events"])
    key = args.x or next((k for k in swept if e.has(k) and e.numeric(k)), None)
    if key is None:
        raise UsageError("boundary needs a numeric swept parameter (--x)")
    speed = "eas" if args.speed == "eas" else "tas"
    x = numeric_key(e, key)
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    rows = []
    kinds = {"flutter_onset": ("o", "-"), "flutter_recovery": ("s", "--"),
             "divergence_onset": ("^", "-."), "divergence_recovery": ("v", ":")}
    modes = sorted(set(e["mode"]), key=_sort_key)
    for j, mode in enumerate(modes):
        for kind, (marker, style) in kinds.items():
            for occ in sorted(set(e["occurrence"][(e["mode"] == mode) & (e["kind"] == kind)])):
                sel = (e["mode"] == mode) & (e["kind"] == kind) & (e["occurrence"] == occ)
                sel &= e["at_sweep_start"] == 0
                if not sel.any():
                    continue
                order = np.argsort(x[sel], kind="stable")
                ax.plot(x[sel][order], e[speed][sel][order], ls=style, marker=marker, ms=3.5,
                        color=f"C{j % 10}",
                        label=f"{mode} {kind.replace('_', ' ')}" + (f" #{int(occ)}" if occ > 1 else ""))
                for i in np.where(sel)[0]:
                    rows.append([x[i], mode, kind, int(occ), e[speed][i], e["case_id"][i]])
    if "refine" in tables:
        r = tables["refine"]
        for i in range(len(r)):
            ax.axvspan(r["low"][i], r["high"][i], color="0.6", alpha=0.5, lw=0)
            ax.axvline(0.5 * (r["low"][i] + r["high"][i]), color="0.4", lw=0.8, ls=":")
        if len(r):
            ax.plot([], [], color="0.4", ls=":", label="located change (refine)")
    ax.set_xlabel(label_of(e, key))
    ax.set_ylabel(f"{speed.upper()} [{e.unit(speed)}]")
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[1]:
        ax.legend(fontsize=7, ncol=2)
    finish(fig, args.output, f"{study}: onset and recovery speeds")
    write_csv(args.output, [key, "mode", "kind", "occurrence", speed, "case_id"], rows)


def plot_envelope(study, swept, tables, args):
    c = select_rows(tables["cases"])
    key = args.x or "flight.altitude"
    alt = numeric_key(c, key)
    if args.mode:
        m = tables["modes"]
        m = m.where(m["mode"] == args.mode)
        lookup = {cid: i for i, cid in enumerate(m["case_id"])}
        idx = [lookup.get(cid) for cid in c["case_id"]]
        pick = lambda col: np.array([m[col][i] if i is not None else np.nan for i in idx])  # noqa
        tas, eas, mach = (pick("flutter_onset_tas"), pick("flutter_onset_eas"),
                          pick("flutter_onset_mach"))
        what = f"{args.mode} flutter onset"
    else:
        tas, eas, mach = (c["first_flutter_tas"], c["first_flutter_eas"], c["first_flutter_mach"])
        what = "first flutter onset (any mode)"
    unit = c.unit("first_flutter_tas")
    order = np.argsort(alt)
    fig, axes = plt.subplots(1, 3, figsize=(10, 4.2), sharey=True)
    for ax, values, name in zip(axes, (eas, tas, mach),
                                (f"EAS [{unit}]", f"TAS [{unit}]", "Mach")):
        ax.plot(values[order], alt[order], "-o", ms=4, color="C3", label="flutter boundary")
        ax.fill_betweenx(alt[order], values[order], np.nanmax(values) * 1.25, color="C3",
                         alpha=0.12, lw=0)
        ax.set_xlabel(name)
        ax.grid(alpha=0.3)
    if args.limit_eas is not None:
        axes[0].axvline(args.limit_eas, color="k", ls="--", lw=1.2,
                        label=args.limit_label or f"limit {args.limit_eas:g} EAS")
        rho_ratio = c["density"][order] / _sea_level_density(unit)
        axes[1].plot(args.limit_eas / np.sqrt(rho_ratio), alt[order], "k--", lw=1.2)
        axes[2].plot(args.limit_eas / np.sqrt(rho_ratio) / c["speed_of_sound"][order], alt[order],
                     "k--", lw=1.2)
        margin = eas - args.limit_eas
        inside = np.nanmin(margin) if np.isfinite(margin).any() else np.nan
        axes[0].set_title(f"least margin {inside:+.4g} {unit} EAS", fontsize=8)
    axes[0].set_ylabel(label_of(c, key))
    axes[0].legend(fontsize=7, loc="upper left")
    finish(fig, args.output, f"{study}: {what} against altitude (shaded: unstable)")
    write_csv(args.output, [key, "eas", "tas", "mach", "density", "case_id"],
              [[alt[i], eas[i], tas[i], mach[i], c["density"][i], c["case_id"][i]]
               for i in order])


def _sea_level_density(unit):
    """ISA sea level (what ccflutter's EAS uses): 101325 Pa / (287.05287 J/(kg K) x 288.15 K)."""
    rho = 101325.0 / (287.05287 * 288.15)
    return rho / 515.378818 if unit == "ft/s" else rho


def _sort_key(v):
    try:
        return (0, float(v))
    except (TypeError, ValueError):
        return (1, str(v))


def _fmt(v):
    try:
        return f"{float(v):g}"
    except (TypeError, ValueError):
        return str(v)


def plot_auto(path, outdir):
    """The plots a study suits: search, boundary (refine or one parameter), envelope, trends
    and a map of two parameters."""
    study, swept, tables = read_tables(path)
    out = pathlib.Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    made = []

    def run(kind, fn, **kw):
        a = argparse.Namespace(x=None, y=None, by=None, mode=None, limit=None, stable=None,
                               speed="tas", limit_eas=None, limit_label=None, outcome=None)
        for k, v in kw.items():
            setattr(a, k, v)
        a.output = str(out / f"{study}_design_{kind}.png")
        try:
            fn(study, swept, tables, a)
            made.append(a.output)
        except (UsageError, ValueError, RuntimeError) as e:  # a study this plot does not suit
            plt.close("all")
            print(f"plot_design.py: {study}: no {kind} plot: {e}", file=sys.stderr)

    numeric = [k for k in swept if tables["cases"].has(k) and tables["cases"].numeric(k)
               and len(set(tables["cases"][k])) > 1]
    if "search" in tables:
        run("search", plot_search)
        return made
    if "flight.altitude" in numeric:
        run("envelope", plot_envelope, x="flight.altitude")
        return made
    if "refine" in tables or len(numeric) == 1:
        if numeric:
            run("boundary", plot_boundary, x=numeric[0])
    if numeric:
        others = [k for k in swept if k != numeric[0]]
        run("trend", plot_trend, x=numeric[0], by=others[0] if others else None,
            outcome="max_required_structural_damping")
    if len(numeric) >= 2:
        run("map", plot_map, x=numeric[0], y=numeric[1], outcome="max_required_structural_damping",
            limit="structural_damping", stable="below")
    return made


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog=__doc__.split("\n", 1)[1])
    p.add_argument("kind", choices=["trend", "map", "search", "boundary", "envelope", "auto"])
    p.add_argument("files", nargs="+", metavar="RESULT.h5")
    p.add_argument("-o", "--output", required=True, help="PNG (a folder for auto)")
    p.add_argument("--x", help="swept parameter on the x axis (envelope: the altitude key)")
    p.add_argument("--y", help="map: swept parameter on the y axis")
    p.add_argument("--by", help="trend/search: one line per value of this swept parameter")
    p.add_argument("--outcome", help="outcome column (modes table with --mode, else cases)")
    p.add_argument("--mode", help="mode label of a per-mode outcome (1B, 2B, 1T, SP, ...)")
    p.add_argument("--limit", help="trend/map: the stated limit, a number or a column name")
    p.add_argument("--stable", choices=["below", "above"], help="map: the stable side of --limit")
    p.add_argument("--speed", choices=["tas", "eas"], default="tas", help="boundary: speed axis")
    p.add_argument("--limit-eas", type=float, help="envelope: limit line in EAS (e.g. 1.15 V_D)")
    p.add_argument("--limit-label", help="envelope: legend text of the limit line")
    p.add_argument("--select", action="append", default=[], metavar="KEY=VALUE",
                   help="only cases with this swept value (repeatable), e.g. fuselage.mass=427.7")
    args = p.parse_args(argv)
    for item in args.select:
        if "=" not in item:
            print(f"plot_design.py: --select {item}: write KEY=VALUE", file=sys.stderr)
            return 2
        SELECT.append(tuple(item.split("=", 1)))
    try:
        if args.kind == "auto":
            for f in args.files:
                plot_auto(f, args.output)
            return 0
        if len(args.files) != 1:
            raise UsageError(f"{args.kind} plots one result file")
        if args.kind in ("trend", "map") and not args.outcome:
            raise UsageError(f"{args.kind} needs --outcome")
        if args.kind == "trend" and not args.x:
            raise UsageError("trend needs --x")
        if args.kind == "map" and not (args.x and args.y):
            raise UsageError("map needs --x and --y")
        study, swept, tables = read_tables(args.files[0])
        {"trend": plot_trend, "map": plot_map, "search": plot_search, "boundary": plot_boundary,
         "envelope": plot_envelope}[args.kind](study, swept, tables, args)
    except UsageError as e:
        print(f"plot_design.py: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())

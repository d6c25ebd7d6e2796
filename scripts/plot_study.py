#!/usr/bin/python3
"""Plot ccflutter study results (HDF5, DESIGN.md section 5) as PNG figures.

For every result file, with <study> its study_name:
    <study>_damping.png     damping ratio zeta against airspeed; one panel per mode when the
                            study has several cases (one line per case), else all modes in one axes
    <study>_frequency.png   frequency Im p [rad/s] against airspeed, same layout
    <study>_<mode>.png      one mode (default 1B) of every case overlaid in one axes: made for the
                            figure studies whose paper figure shows only 1B (fig09 ... fig12), or
                            for each mode given with --modes
    <study>_<case>_locus.png  with --root-locus: the tracked roots in the complex plane per case

Real roots (Im p = 0) have zeta = +-1; they are drawn as triangles on the axes edge (up: stable,
down: unstable) so that the oscillatory branches keep a readable scale. Crossings of the zero
damping line from the crossings table are marked (circle: flutter, diamond: divergence; filled:
onset, open: recovery); an onset at the first airspeed only says the sweep starts unstable and
is not marked. Failed cases are skipped with a note.

Usage:
    /usr/bin/python3 scripts/plot_study.py RESULT.h5 [RESULT.h5 ...] -o results/plots
        [--root-locus] [--modes 1B,SP] [--dpi 120]
Exit status: 0 on success, 2 if an input cannot be read as a ccflutter result file.
"""

import argparse
import dataclasses
import pathlib
import re
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
import numpy as np  # noqa: E402
from matplotlib.gridspec import GridSpec  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

try:
    import h5py
except ImportError:  # pragma: no cover - reported by main()
    h5py = None

# Studies whose paper figure shows the 1B damping of every case (PAPER_RESULTS.md, Figs. 9-12).
ONE_MODE_STUDY_PREFIXES = ("fig09", "fig10", "fig11", "fig12")
ONE_MODE_DEFAULT = ("1B",)

CASE_COLORS = list(plt.get_cmap("tab10").colors)
MODE_COLORS = {"SP": "#d62728", "1B": "#1f77b4", "2B": "#2ca02c", "1T": "#ff7f0e",
               "2T": "#9467bd", "3B": "#8c564b", "PH": "#e377c2"}
EXTRA_MODE_COLORS = ["#17becf", "#bcbd22", "#7f7f7f", "#9467bd", "#8c564b", "#e377c2"]
LINE_STYLES = ["-", (0, (6, 2)), (0, (6, 2, 1.5, 2)), (0, (1.5, 1.5)),
               (0, (10, 2, 2, 2, 2, 2))]
LOCUS_MARKERS = ["o", "s", "^", "D", "v", "P", "X", "*"]

STYLE = {
    "figure.dpi": 100,
    "font.size": 9,
    "axes.titlesize": 10,
    "axes.labelsize": 9,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "grid.linewidth": 0.6,
    "legend.fontsize": 8,
    "legend.framealpha": 0.9,
    "lines.linewidth": 1.4,
    "savefig.bbox": "tight",
}


class ResultReadError(Exception):
    """An input that cannot be read as a ccflutter result file."""


@dataclasses.dataclass
class Crossing:
    mode: str
    kind: str          # flutter_onset, flutter_recovery, divergence_onset, divergence_recovery
    velocity: float
    frequency: float
    damping: float     # the damping threshold crossed
    at_sweep_start: bool


@dataclasses.dataclass
class Case:
    id: str
    index: int
    velocity: np.ndarray      # [nV]
    damping: np.ndarray       # [nV, nM]
    frequency: np.ndarray     # [nV, nM] rad/s
    eigenvalue: np.ndarray    # [nV, nM] complex rad/s
    real_root: np.ndarray     # [nV, nM] bool, Im p == 0
    flagged: np.ndarray       # [nV, nM] bool, tracking flagged as ambiguous
    labels: list
    crossings: list
    parameters: dict          # swept key -> value text


@dataclasses.dataclass
class Study:
    path: str
    name: str
    description: str
    cases: list
    swept_keys: list
    velocity_units: str
    frequency_units: str
    eigenvalue_units: str


# ----------------------------------------------------------------------------------------------
# Reading


def text(value):
    """A str from an HDF5 string value (bytes, str, numpy scalar or 0-d array)."""
    if isinstance(value, np.ndarray):
        value = value[()] if value.shape == () else (value.tolist()[0] if value.size else "")
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    return str(value)


def texts(dataset):
    return [text(v) for v in np.asarray(dataset[()]).reshape(-1)]


def units_of(node, default=""):
    u = node.attrs.get("units") if node is not None else None
    return default if u is None else text(u)


def study_description(study_yaml):
    """The description: line of the study YAML (no YAML parser needed)."""
    m = re.search(r"^description:[ \t]*(.*?)[ \t]*$", study_yaml, re.MULTILINE)
    if not m:
        return ""
    d = m.group(1)
    d = re.sub(r"\s+#.*$", "", d) if not d.startswith(("'", '"')) else d
    if len(d) >= 2 and d[0] == d[-1] and d[0] in "'\"":
        d = d[1:-1]
    return d.strip()


def as_complex(data):
    """Complex array from a complex dataset or a compound {r, i} one."""
    data = np.asarray(data)
    if data.dtype.names:
        names = data.dtype.names
        re_name = "r" if "r" in names else names[0]
        im_name = "i" if "i" in names else names[1]
        return data[re_name].astype(float) + 1j * data[im_name].astype(float)
    return data.astype(complex)


def read_table(group, name):
    if name not in group:
        return np.zeros(0)
    data = group[name][()]
    return np.asarray(data).reshape(-1)


def read_case(group, swept, position):
    """A Case from /cases/<id>, or (None, reason) when it cannot be plotted; position is its
    row in the /study tables (swept values)."""
    cid = text(group.attrs.get("id", group.name.rsplit("/", 1)[-1]))
    status = text(group.attrs.get("status", "ok"))
    if status == "failed":
        msg = text(group.attrs.get("message", ""))
        return None, f"case '{cid}' failed" + (f": {msg}" if msg else "")
    for name in ("velocity", "damping", "frequency", "mode_label"):
        if name not in group:
            return None, f"case '{cid}' has no '{name}' dataset"
    velocity = np.asarray(group["velocity"][()], dtype=float).reshape(-1)
    damping = np.asarray(group["damping"][()], dtype=float)
    frequency = np.asarray(group["frequency"][()], dtype=float)
    labels = texts(group["mode_label"])
    n_v, n_m = velocity.size, len(labels)
    if n_v == 0 or n_m == 0:
        return None, f"case '{cid}' has no data ({n_v} airspeeds, {n_m} modes)"
    if damping.shape != (n_v, n_m) or frequency.shape != (n_v, n_m):
        return None, (f"case '{cid}' has inconsistent shapes: velocity [{n_v}], modes [{n_m}], "
                      f"damping {list(damping.shape)}, frequency {list(frequency.shape)}")
    eig = None
    if "eigenvalue" in group:
        eig = as_complex(group["eigenvalue"][()])
        if eig.shape != (n_v, n_m):
            eig = None
    if eig is None:  # rebuild p from zeta and Im p where possible (zeta = -Re p / |p|)
        with np.errstate(invalid="ignore", divide="ignore"):
            re_p = -damping * frequency / np.sqrt(np.maximum(1.0 - damping**2, 1e-300))
        eig = np.where(np.abs(damping) >= 1.0, -np.sign(damping), re_p) + 1j * frequency
    real_root = eig.imag == 0.0
    flagged = np.zeros((n_v, n_m), dtype=bool)
    if "tracking_flagged" in group and group["tracking_flagged"].shape == (n_v, n_m):
        flagged = np.asarray(group["tracking_flagged"][()]) != 0
    # Repeated labels would merge two modes into one panel: make them unique.
    seen = {}
    for j, lab in enumerate(labels):
        if lab in seen:
            seen[lab] += 1
            labels[j] = f"{lab}#{seen[lab]}"
        else:
            seen[lab] = 1
    crossings = []
    for row in read_table(group, "crossings"):
        names = row.dtype.names or ()
        try:
            crossings.append(Crossing(
                mode=text(row["mode"]), kind=text(row["kind"]),
                velocity=float(row["velocity"]),
                frequency=float(row["frequency"]) if "frequency" in names else np.nan,
                damping=float(row["damping_threshold"]) if "damping_threshold" in names else 0.0,
                at_sweep_start=bool(row["at_sweep_start"]) if "at_sweep_start" in names
                else False))
        except (ValueError, KeyError):
            continue
    parameters = {k: v[position] for k, v in swept.items() if position < len(v)}
    index = int(group.attrs.get("index", position))
    return Case(cid, index, velocity, damping, frequency, eig, real_root, flagged, labels,
                crossings, parameters), None


def read_study(path):
    """Read a result file; ResultReadError if it is not a readable ccflutter result."""
    if not pathlib.Path(path).is_file():
        raise ResultReadError(f"{path}: no such file")
    try:
        f = h5py.File(path, "r")
    except (OSError, ValueError) as e:
        raise ResultReadError(f"{path}: cannot open as HDF5: {e}") from None
    with f:
        try:
            schema = text(f.attrs.get("schema", ""))
            if schema != "ccflutter":
                raise ResultReadError(f"{path}: not a ccflutter result file "
                                      f"(schema '{schema or 'missing'}')")
            version = text(f.attrs.get("schema_version", ""))
            if not version.startswith("1."):
                raise ResultReadError(f"{path}: unsupported schema_version '{version}'")
            if "cases" not in f:
                raise ResultReadError(f"{path}: no /cases group")
            name = text(f.attrs.get("study_name", "")) or pathlib.Path(path).stem
            yaml_text = text(f["provenance/study_yaml"][()]) \
                if "provenance/study_yaml" in f else ""
            description = study_description(yaml_text)
            swept_keys, swept, rows = [], {}, {}
            if "study" in f:
                st = f["study"]
                keys = st.attrs.get("swept_keys")
                if isinstance(keys, (str, bytes)):
                    swept_keys = [text(keys)]
                elif keys is not None and getattr(keys, "shape", None) not in (None, ()):
                    swept_keys = [text(k) for k in np.asarray(keys).reshape(-1)]
                for k in swept_keys:
                    if k in st:
                        ds = st[k]
                        yt = ds.attrs.get("yaml_text")
                        vals = ([text(v) for v in np.asarray(yt).reshape(-1)] if yt is not None
                                and getattr(yt, "shape", None) not in (None, ()) else texts(ds))
                        swept[k] = vals
                if "case_id" in st:  # the row of each case in the /study tables
                    rows = {cid: r for r, cid in enumerate(texts(st["case_id"]))}
            groups = [(g, i) for i, g in enumerate(f["cases"].values())
                      if isinstance(g, h5py.Group)]
            groups.sort(key=lambda gi: int(gi[0].attrs.get("index", gi[1])))
            cases, notes = [], []
            v_units = f_units = e_units = ""
            for g, i in groups:
                cid = text(g.attrs.get("id", g.name.rsplit("/", 1)[-1]))
                row = rows.get(cid, int(g.attrs.get("index", i)))
                case, why = read_case(g, swept, row)
                if case is None:
                    notes.append(why)
                    continue
                cases.append(case)
                if not v_units:
                    unit_system = text(g.attrs.get("units", "US"))
                    v_units = units_of(g["velocity"], "ft/s" if unit_system == "US" else "m/s")
                    f_units = units_of(g["frequency"], "rad/s")
                    e_units = units_of(g.get("eigenvalue"), "rad/s")
        except ResultReadError:
            raise
        except (OSError, KeyError, ValueError, TypeError) as e:
            raise ResultReadError(f"{path}: cannot read result file: {e}") from None
    study = Study(str(path), name, description, cases, swept_keys, v_units or "ft/s",
                  f_units or "rad/s", e_units or "rad/s")
    return study, notes


# ----------------------------------------------------------------------------------------------
# Styling helpers


def mode_color(label, order):
    base = label.split("#")[0]
    if base in MODE_COLORS:
        return MODE_COLORS[base]
    extra = [m for m in order if m.split("#")[0] not in MODE_COLORS]
    return EXTRA_MODE_COLORS[extra.index(label) % len(EXTRA_MODE_COLORS)]


def case_styles(study):
    """(colour, line style) per case. When one swept key splits the cases into equal families
    (a product, e.g. sweep x variant), the line style shows that key and the colour the rest;
    otherwise every case gets its own colour (and a line style that changes with it)."""
    cases = study.cases
    n = len(cases)
    keys = [k for k in study.swept_keys if all(k in c.parameters for c in cases)]
    best = None
    if n >= 4 and len(keys) >= 2:
        for k in keys:
            values = list(dict.fromkeys(c.parameters[k] for c in cases))
            m = len(values)
            if not 2 <= m <= len(LINE_STYLES) or n % m:
                continue
            rest = [tuple(c.parameters[o] for o in keys if o != k) for c in cases]
            groups = list(dict.fromkeys(rest))
            if len(groups) * m != n or len(set(zip(rest, (c.parameters[k] for c in cases)))) != n:
                continue
            changes = sum(cases[i].parameters[k] != cases[i - 1].parameters[k]
                          for i in range(1, n))
            if best is None or changes < best[0]:
                best = (changes, k, values, groups, rest)
    if best is not None:
        _, k, values, groups, rest = best
        return [(CASE_COLORS[groups.index(rest[i]) % len(CASE_COLORS)],
                 LINE_STYLES[values.index(c.parameters[k])]) for i, c in enumerate(cases)], k
    palette = CASE_COLORS if n <= 10 else list(plt.get_cmap("tab20").colors)
    # Line styles change with the colour so that coinciding curves stay visible.
    return [(palette[i % len(palette)], LINE_STYLES[i % len(LINE_STYLES)])
            for i in range(n)], None


def study_title(study, what):
    title = f"{study.name}: {what}"
    if study.description:
        title += "\n" + "\n".join(textwrap.wrap(study.description, 110))
    return title


def velocity_label(study):
    return f"Velocity ({study.velocity_units})"


def frequency_label(study):
    return f"Frequency ({study.frequency_units})"


DAMPING_LABEL = r"Damping ratio $\zeta$"


def padded_limits(values, include_zero):
    """(lo, hi) around the finite values with a margin; zero included when asked."""
    v = values[np.isfinite(values)]
    if not v.size:
        return (-1.0, 1.0) if include_zero else (0.0, 1.0)
    lo, hi = float(v.min()), float(v.max())
    if include_zero:
        lo, hi = min(lo, 0.0), max(hi, 0.0)
    span = hi - lo
    if span < 1e-9 * max(1.0, abs(hi)):
        span = max(abs(hi), 1e-2)
    return lo - 0.06 * span, hi + 0.06 * span


def mode_series(case, label):
    """Column j of the case for a mode label, or None."""
    return case.labels.index(label) if label in case.labels else None


CROSSING_MARKERS = {"flutter": "o", "divergence": "D"}


def plot_crossings(ax, case, label, color, quantity):
    for c in case.crossings:
        if c.mode != label or c.at_sweep_start:
            continue
        family = c.kind.split("_")[0]
        marker = CROSSING_MARKERS.get(family, "s")
        onset = c.kind.endswith("onset")
        if quantity == "damping":
            y = c.damping
        else:
            y = c.frequency if np.isfinite(c.frequency) else 0.0
        ax.plot([c.velocity], [y], linestyle="none", marker=marker, markersize=5,
                markeredgewidth=1.2, markeredgecolor=color,
                markerfacecolor=color if onset else "white", zorder=5)


@dataclasses.dataclass
class Series:
    """One mode of one case as drawn in a panel."""
    case: Case
    column: int
    color: tuple
    linestyle: object
    label: str


def panel(ax, series, quantity):
    """Draw the series of one panel (damping or frequency against airspeed).

    Oscillatory roots are lines. Real roots (Im p = 0; zeta = +-1, frequency 0) would squash
    the oscillatory part, so they go to grey bands outside its range, one row per series:
    damping above (stable, zeta = +1) and below (unstable, zeta = -1); frequency below 0.
    Returns True when some real roots were drawn."""
    ys, reals = [], []
    for s in series:
        data = s.case.damping if quantity == "damping" else s.case.frequency
        ys.append(np.asarray(data[:, s.column], dtype=float))
        reals.append(s.case.real_root[:, s.column] & np.isfinite(ys[-1]))
    osc = np.concatenate([np.where(r, np.nan, y) for y, r in zip(ys, reals)]) \
        if ys else np.zeros(0)
    if quantity == "damping":
        lo, hi = padded_limits(osc, include_zero=True)
        top_rows = [k for k, (y, r) in enumerate(zip(ys, reals)) if (r & (y > 0)).any()]
        bottom_rows = [k for k, (y, r) in enumerate(zip(ys, reals)) if (r & (y <= 0)).any()]
    else:
        finite = osc[np.isfinite(osc)]
        near_zero = finite.size and finite.min() < 0.35 * finite.max()
        top_rows = []
        bottom_rows = [k for k, r in enumerate(reals) if r.any()]
        lo, hi = padded_limits(osc, include_zero=bool(near_zero or bottom_rows))
    span = hi - lo
    n_rows = max(len(top_rows), len(bottom_rows), 1)
    row = min(0.035, 0.2 / n_rows) * span
    top_band = (len(top_rows) + 0.5) * row if top_rows else 0.0
    bottom_band = (len(bottom_rows) + 0.5) * row if bottom_rows else 0.0
    if top_rows:
        ax.axhspan(hi, hi + top_band, color="0.92", zorder=0, linewidth=0)
    if bottom_rows:
        ax.axhspan(lo - bottom_band, lo, color="0.92", zorder=0, linewidth=0)
    for k, (s, y, real) in enumerate(zip(series, ys, reals)):
        v = s.case.velocity
        line_y = np.where(real, np.nan, y)
        ax.plot(v, line_y, color=s.color, linestyle=s.linestyle, label=s.label, zorder=3)
        # An oscillatory point between real roots would be invisible as a line.
        ok = np.isfinite(line_y)
        iso = ok & ~np.r_[False, ok[:-1]] & ~np.r_[ok[1:], False]
        if iso.any():
            ax.plot(v[iso], y[iso], linestyle="none", marker=".", color=s.color, markersize=4)
        if quantity == "damping":
            groups = ((real & (y > 0), top_rows, lambda i: hi + (i + 0.75) * row, "^"),
                      (real & (y <= 0), bottom_rows, lambda i: lo - (i + 0.75) * row, "v"))
        else:
            groups = ((real, bottom_rows, lambda i: lo - (i + 0.75) * row, "|"),)
        for mask, rows, where, marker in groups:
            if mask.any():
                ax.plot(v[mask], np.full(mask.sum(), where(rows.index(k))), linestyle="none",
                        marker=marker, markersize=3.2, markeredgewidth=0.9, color=s.color,
                        zorder=3)
        flagged = s.case.flagged[:, s.column] & ok
        if flagged.any():
            ax.plot(v[flagged], y[flagged], linestyle="none", marker="x", markersize=5,
                    color="0.3", zorder=6)
        plot_crossings(ax, s.case, s.case.labels[s.column], s.color, quantity)
    ax.set_ylim(lo - bottom_band, hi + top_band)
    ax.axhline(0.0, color="k", linewidth=0.8, zorder=2)
    return bool(top_rows or bottom_rows)


def any_flagged(study):
    return any(c.flagged.any() for c in study.cases)


def has_crossings(study, modes):
    return any(not x.at_sweep_start and x.mode in modes for c in study.cases for x in c.crossings)


def marker_note(study, quantity, real_roots, modes):
    parts = []
    if quantity == "damping" and real_roots:
        parts.append("real roots (Im p = 0, \u03B6 = \u00B11) drawn in the grey bands, one row "
                     "per line: \u25B2 top = stable, \u25BC bottom = unstable")
    elif real_roots:
        parts.append("real roots (Im p = 0) drawn as | in the grey band below 0, one row per line")
    if has_crossings(study, modes):
        parts.append("crossings: \u25CF flutter onset, \u25CB recovery, \u25C6 divergence "
                     "onset, \u25C7 recovery (an onset at the first airspeed is not marked)")
    if any_flagged(study):
        parts.append("\u00D7 tracking flagged as ambiguous")
    return "\n".join(parts)


def mode_order(study, selected):
    labels = []
    for c in study.cases:
        for lab in c.labels:
            if lab not in labels:
                labels.append(lab)
    if selected:
        labels = [m for m in selected if m in labels]
    return labels


def add_note(fig, note):
    """The marker key under the axes (after the layout is final)."""
    fig.text(0.01, 0.005, note, fontsize=7.5, va="bottom", ha="left", color="0.25",
             linespacing=1.3)


def note_height(fig, note):
    """Fraction of the figure height the note needs."""
    if not note:
        return 0.01
    return (0.17 * (note.count("\n") + 1) + 0.08) / fig.get_figheight()


# ----------------------------------------------------------------------------------------------
# Figures


def legend_right(fig, handles, title, width_in):
    """A legend in the right margin of width_in inches, top-aligned with the axes."""
    top = max(ax.get_position().y1 for ax in fig.axes if ax.get_visible())
    fig.legend(handles=handles, title=title, loc="upper left",
               bbox_to_anchor=(1.0 - (width_in - 0.1) / fig.get_figwidth(), top),
               borderaxespad=0, fontsize=8, title_fontsize=8)


def case_legend_width(study, title):
    longest = max([len(c.id) for c in study.cases] + [len(title) * 0.9])
    return 0.9 + 0.062 * longest


def figure_versus_airspeed(study, quantity, modes):
    """<study>_damping / _frequency: one panel per mode (several cases) or one axes."""
    cases = study.cases
    ylabel = DAMPING_LABEL if quantity == "damping" else frequency_label(study)
    what = "damping ratio" if quantity == "damping" else "frequency (Im p)"
    if len(cases) == 1:
        case = cases[0]
        series = [Series(case, mode_series(case, m), mode_color(m, modes), "-", m)
                  for m in modes]
        width = 1.2
        fig, ax = plt.subplots(figsize=(7.5 + width, 5.2))
        real_roots = panel(ax, series, quantity)
        ax.set_xlabel(velocity_label(study))
        ax.set_ylabel(ylabel)
        note = marker_note(study, quantity, real_roots, modes)
        fig.suptitle(study_title(study, what), fontsize=10)
        fig.tight_layout(rect=(0, note_height(fig, note), 1.0 - width / fig.get_figwidth(), 1))
        handles = [Line2D([], [], color=s.color, label=s.label) for s in series]
        legend_right(fig, handles, "mode", width)
        add_note(fig, note)
        return fig
    styles, style_key = case_styles(study)
    title = "case" + (f" (line style: {style_key})" if style_key else "")
    n = len(modes)
    ncols = 1 if n == 1 else 2
    nrows = (n + ncols - 1) // ncols
    spare = nrows * ncols > n  # an empty panel slot takes the legend
    width = 0.0 if spare else case_legend_width(study, title)
    fig, axes = plt.subplots(nrows, ncols, figsize=(5.6 * ncols + width, 3.5 * nrows + 1.3),
                             squeeze=False, sharex=True)
    real_roots = False
    for k, m in enumerate(modes):
        ax = axes[k // ncols][k % ncols]
        series = [Series(c, mode_series(c, m), col, ls, c.id)
                  for c, (col, ls) in zip(cases, styles) if m in c.labels]
        real_roots |= panel(ax, series, quantity)
        ax.set_title(f"mode {m}", fontsize=9, loc="left", fontweight="bold")
        ax.set_ylabel(ylabel)
        if k + ncols >= n:  # lowest panel of its column
            ax.set_xlabel(velocity_label(study))
            ax.xaxis.set_tick_params(labelbottom=True)
    for k in range(n, nrows * ncols):
        axes[k // ncols][k % ncols].set_visible(False)
    handles = [Line2D([], [], color=col, linestyle=ls, label=c.id)
               for c, (col, ls) in zip(cases, styles)]
    note = marker_note(study, quantity, real_roots, modes)
    fig.suptitle(study_title(study, what), fontsize=10)
    fig.tight_layout(rect=(0, note_height(fig, note), 1.0 - width / fig.get_figwidth(), 1))
    if spare:
        slot = axes[nrows - 1][ncols - 1].get_position()
        fig.legend(handles=handles, title=title, loc="upper left",
                   bbox_to_anchor=(slot.x0, slot.y1), borderaxespad=0, fontsize=8,
                   title_fontsize=8)
    else:
        legend_right(fig, handles, title, width)
    add_note(fig, note)
    return fig


def figure_one_mode(study, mode):
    """<study>_<mode>: the damping of one mode, every case overlaid (the paper's Figs. 9-12)."""
    styles, style_key = case_styles(study)
    series = [Series(c, c.labels.index(mode), col, ls, c.id)
              for c, (col, ls) in zip(study.cases, styles) if mode in c.labels]
    title = "case" + (f" (line style: {style_key})" if style_key else "")
    width = case_legend_width(study, title)
    fig, ax = plt.subplots(figsize=(7.5 + width, 5.2))
    real_roots = panel(ax, series, "damping")
    ax.set_xlabel(velocity_label(study))
    ax.set_ylabel(DAMPING_LABEL + f" of mode {mode}")
    note = marker_note(study, "damping", real_roots, [mode])
    fig.suptitle(study_title(study, f"{mode} damping ratio, all cases"), fontsize=10)
    fig.tight_layout(rect=(0, note_height(fig, note), 1.0 - width / fig.get_figwidth(), 1))
    if series:
        legend_right(fig, [Line2D([], [], color=s.color, linestyle=s.linestyle, label=s.label)
                           for s in series], title, width)
    add_note(fig, note)
    return fig


def figure_locus(study, case, modes):
    """<study>_<case>_locus: Re p against Im p per mode, airspeed as colour."""
    cols = [(m, case.labels.index(m)) for m in modes if m in case.labels]
    n = len(cols)
    ncols = 2 if n > 1 else 1
    nrows = max(1, (n + ncols - 1) // ncols)
    fig = plt.figure(figsize=(6.0 + 3.4 * ncols, max(5.2, 2.7 * nrows + 1.2)))
    gs = GridSpec(nrows, 1 + ncols, figure=fig, width_ratios=[6.0 / 3.4 * 1.0] + [1.0] * ncols)
    overview = fig.add_subplot(gs[:, 0])
    vmin, vmax = float(np.nanmin(case.velocity)), float(np.nanmax(case.velocity))
    if vmax <= vmin:
        vmax = vmin + 1.0
    norm = matplotlib.colors.Normalize(vmin, vmax)
    cmap = plt.get_cmap("viridis")
    scatter = None
    zooms = []
    for k, (m, j) in enumerate(cols):
        color = mode_color(m, modes)
        marker = LOCUS_MARKERS[k % len(LOCUS_MARKERS)]
        p = case.eigenvalue[:, j]
        zoom = fig.add_subplot(gs[k // ncols, 1 + k % ncols])
        zooms.append(zoom)
        for ax, size in ((overview, 16), (zoom, 20)):
            ax.plot(p.real, p.imag, color=color, linewidth=1.2, zorder=2,
                    label=m if ax is overview else None)
            scatter = ax.scatter(p.real, p.imag, c=case.velocity, cmap=cmap, norm=norm,
                                 s=size, marker=marker, edgecolors="none", zorder=3)
            ax.plot([p.real[0]], [p.imag[0]], linestyle="none", marker=marker, markersize=8,
                    markerfacecolor="none", markeredgecolor="k", markeredgewidth=1.0, zorder=4)
        zoom.set_title(f"mode {m}", fontsize=9, loc="left")
        zoom.axvline(0.0, color="k", linewidth=0.8, zorder=1)  # the stability boundary
        if p.imag.min() < 0.3 * max(p.imag.max(), 1e-12):
            zoom.axhline(0.0, color="0.5", linewidth=0.6, zorder=1)
        zoom.set_xlabel(f"Re p ({study.eigenvalue_units})", fontsize=8)
        zoom.set_ylabel(f"Im p ({study.eigenvalue_units})", fontsize=8)
        zoom.tick_params(labelsize=7)
        zoom.margins(0.12)
    overview.axvline(0.0, color="k", linewidth=0.8, zorder=1)
    overview.axhline(0.0, color="0.5", linewidth=0.6, zorder=1)
    overview.set_xlabel(f"Re p ({study.eigenvalue_units})")
    overview.set_ylabel(f"Im p ({study.eigenvalue_units})")
    overview.set_title("all tracked roots (upper half plane)", fontsize=9, loc="left")
    overview.margins(0.06)
    handles = [Line2D([], [], color=mode_color(m, modes), marker=LOCUS_MARKERS[k % 8],
                      markerfacecolor="0.8", label=m) for k, (m, _) in enumerate(cols)]
    handles.append(Line2D([], [], linestyle="none", marker="o", markerfacecolor="none",
                          markeredgecolor="k", markersize=8,
                          label=f"V = {vmin:g} {study.velocity_units}"))
    # Under the axes: a legend inside would cover some locus.
    overview.legend(handles=handles, title="mode", loc="upper center",
                    bbox_to_anchor=(0.5, -0.09), ncol=min(len(handles), 5), fontsize=8,
                    title_fontsize=8)
    fig.suptitle(study_title(study, f"root locus of case {case.id}"), fontsize=10)
    fig.tight_layout(rect=(0, 0, 0.93, 1))
    if scatter is not None:
        cax = fig.add_axes((0.94, 0.12, 0.015, 0.72))
        cax.grid(False)
        fig.colorbar(scatter, cax=cax, label=velocity_label(study))
    return fig


# ----------------------------------------------------------------------------------------------
# Driver


def safe_name(name):
    return re.sub(r"[^A-Za-z0-9._+-]+", "_", name).strip("_") or "case"


def save(fig, path, dpi, written):
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    written.append(str(path))


def plot_study(study, outdir, args, written):
    if not study.cases:
        print(f"note: {study.path}: no plottable cases, no plots written")
        return
    selected = [m.strip() for m in args.modes.split(",") if m.strip()] if args.modes else []
    modes = mode_order(study, selected)
    if selected:
        missing = [m for m in selected if m not in modes]
        if missing:
            print(f"note: {study.path}: no mode {', '.join(missing)} in this study")
        if not modes:
            print(f"note: {study.path}: none of the modes {args.modes} present, no plots")
            return
    stem = safe_name(study.name)
    save(figure_versus_airspeed(study, "damping", modes), outdir / f"{stem}_damping.png",
         args.dpi, written)
    save(figure_versus_airspeed(study, "frequency", modes), outdir / f"{stem}_frequency.png",
         args.dpi, written)
    one_mode = modes if selected else (
        [m for m in ONE_MODE_DEFAULT if m in modes]
        if study.name.startswith(ONE_MODE_STUDY_PREFIXES) else [])
    for m in one_mode:
        save(figure_one_mode(study, m), outdir / f"{stem}_{safe_name(m)}.png", args.dpi,
             written)
    if args.root_locus:
        used = set()
        for c in study.cases:
            name = safe_name(c.id)
            if name in used:
                name = f"{name}_{c.index}"
            used.add(name)
            save(figure_locus(study, c, modes), outdir / f"{stem}_{name}_locus.png", args.dpi,
                 written)


def parse_args(argv):
    p = argparse.ArgumentParser(
        description="Plot ccflutter study results (damping, frequency, root locus) as PNGs.")
    p.add_argument("results", nargs="+", metavar="RESULT.h5", help="ccflutter result files")
    p.add_argument("-o", "--output", default="results/plots", metavar="DIR",
                   help="output folder (default: %(default)s)")
    p.add_argument("--root-locus", action="store_true",
                   help="also write <study>_<case>_locus.png for every case")
    p.add_argument("--modes", default="", metavar="LIST",
                   help="comma-separated mode labels to plot (e.g. 1B,SP); also writes one "
                        "all-cases damping plot <study>_<mode>.png per listed mode")
    p.add_argument("--dpi", type=int, default=120, help="PNG resolution (default: %(default)s)")
    return p.parse_args(argv)


def main(argv=None) -> int:
    args = parse_args(argv)
    if h5py is None:
        print("error: h5py is not available (run with /usr/bin/python3)", file=sys.stderr)
        return 2
    if args.dpi <= 0:
        print(f"error: --dpi must be > 0, got {args.dpi}", file=sys.stderr)
        return 2
    outdir = pathlib.Path(args.output)
    try:
        outdir.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        print(f"error: cannot create output folder '{outdir}': {e}", file=sys.stderr)
        return 1
    plt.rcParams.update(STYLE)
    written, status = [], 0
    for path in args.results:
        try:
            study, notes = read_study(path)
        except ResultReadError as e:
            print(f"error: {e}", file=sys.stderr)
            status = 2
            continue
        for note in notes:
            print(f"note: {path}: skipped {note}")
        plot_study(study, outdir, args, written)
    print(f"wrote {len(written)} PNG file(s):")
    for w in written:
        print(f"  {w}")
    return status


if __name__ == "__main__":
    sys.exit(main())

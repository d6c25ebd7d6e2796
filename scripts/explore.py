#!/usr/bin/python3
"""Write the study explorer: one self-contained HTML page per ccflutter result file.

The page works offline from a plain file: the study's data are embedded as JSON, the page's own
JavaScript and CSS (scripts/explore/) and the chart library (uPlot, from the npm registry, pinned
in package.json / package-lock.json and installed by `make deps` into node_modules/) are inlined,
and a Content-Security-Policy forbids every network load. A page of the paper's studies is about
0.2-0.5 MB and opens in well under a second (docs/EXPLORER.md gives the measurements).

What the page shows (docs/EXPLORER.md):
  - provenance: the study YAML, software version, git commit, creation date, command line;
  - the outcome table, one row per case, sortable and filterable. Until the study-level outcome
    table exists in the file (DESIGN.md section 5 extension, design-space issue), it is derived
    here from each case's `crossings` and `min_damping` tables (derive_outcomes below);
  - the damping ratio and frequency against airspeed of the selected cases, one panel per mode,
    with crossings, the damping threshold and the real-root bands of scripts/plot_study.py;
    their root loci;
  - for swept studies, a trend plot (an outcome against one swept parameter, one line per value
    of the others) and a map over two swept parameters, both linked to the table;
  - the flutter mode shape at a crossing and a tornado chart of sensitivities, only when the
    file holds those datasets (read_mode_shapes, read_sensitivities).

Curves are decimated only where it is invisible: a curve with more airspeeds than
MAX_POINTS_PER_CURVE keeps, per pixel column, its extremes and every real/oscillatory switch.
Numbers are written with 7 significant digits (curves) or in full (table values).

Usage:
    /usr/bin/python3 scripts/explore.py RESULT.h5 [-o PAGE.html]
    /usr/bin/python3 scripts/explore.py RESULT.h5 [RESULT.h5 ...] -d DIR   (DIR/<stem>.html each)
    /usr/bin/python3 scripts/explore.py --index INDEX.html [--report REPORT.md] RESULT.h5 ...
Exit status: 0 success, 2 an input is not a readable ccflutter result file or an asset is
missing (message says what to do), 3 the page cannot be written.
"""

import argparse
import html
import json
import math
import os
import pathlib
import re
import sys
import tempfile

try:
    import h5py
    import numpy as np
except ImportError:  # pragma: no cover - reported by main()
    h5py = None

ROOT = pathlib.Path(__file__).resolve().parent.parent
ASSETS = ROOT / "scripts" / "explore"
UPLOT = ROOT / "node_modules" / "uplot" / "dist"

PAGE_SCHEMA = "ccflutter-explorer"
PAGE_VERSION = 1
# A plot is at most ~1500 px wide: more points per curve than that cannot be seen.
MAX_POINTS_PER_CURVE = 1500
CURVE_DIGITS = 7

# Units of the swept config keys users sweep most (docs/CONFIG.md: angles in degrees, the rest in
# the units of `units`). A key not listed is shown without a unit.
PARAMETER_UNITS = {
    "US": {"wing.sweep": "deg", "flight.alpha": "deg", "wing.root_offset": "ft",
           "wing.semispan": "ft", "wing.chord": "ft", "flight.altitude": "ft",
           "fuselage.mass": "slug", "fuselage.pitch_inertia": "slug ft^2",
           "wing.mass_per_length": "slug/ft", "wing.inertia_per_length": "slug ft^2/ft",
           "wing.EI": "lbf ft^2", "wing.GJ": "lbf ft^2", "tail.area": "ft^2", "tail.arm": "ft",
           "flight.density": "slug/ft^3", "flight.speed_of_sound": "ft/s",
           "tail.lift_slope": "1/rad", "wing.structural_damping": "1"},
    "SI": {"wing.sweep": "deg", "flight.alpha": "deg", "wing.root_offset": "m",
           "wing.semispan": "m", "wing.chord": "m", "flight.altitude": "m",
           "fuselage.mass": "kg", "fuselage.pitch_inertia": "kg m^2",
           "wing.mass_per_length": "kg/m", "wing.inertia_per_length": "kg m^2/m",
           "wing.EI": "N m^2", "wing.GJ": "N m^2", "tail.area": "m^2", "tail.arm": "m",
           "flight.density": "kg/m^3", "flight.speed_of_sound": "m/s",
           "tail.lift_slope": "1/rad", "wing.structural_damping": "1"},
}


class InputError(Exception):
    """An input that cannot be turned into a page (exit code 2)."""


# ----------------------------------------------------------------------------------------------
# Reading HDF5 values


def text(value):
    """A str from an HDF5 string value (bytes, str, numpy scalar or 0-d array)."""
    if isinstance(value, np.ndarray):
        value = value[()] if value.shape == () else (value.tolist()[0] if value.size else "")
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    return str(value)


def texts(value):
    if isinstance(value, h5py.Empty):  # an empty attribute (a study without swept keys)
        return []
    if isinstance(value, (str, bytes)):
        return [text(value)]
    return [text(v) for v in np.asarray(value).reshape(-1)]


def number(x, digits=None):
    """A JSON number (None for NaN/inf), rounded to `digits` significant digits if given."""
    x = float(x)
    if not math.isfinite(x):
        return None
    if digits is None or x == 0.0:
        return x
    return float(f"{x:.{digits}g}")


def numbers(values, digits=CURVE_DIGITS):
    return [number(x, digits) for x in np.asarray(values, dtype=float).reshape(-1)]


def as_complex(data):
    """Complex array from a complex dataset or a compound {r, i} one."""
    data = np.asarray(data)
    if data.dtype.names:
        names = data.dtype.names
        re_name = "r" if "r" in names else names[0]
        im_name = "i" if "i" in names else names[1]
        return data[re_name].astype(float) + 1j * data[im_name].astype(float)
    return data.astype(complex)


def table_rows(group, name):
    """Rows of a compound table dataset as dicts (str for strings, float/int otherwise)."""
    if name not in group:
        return []
    data = np.asarray(group[name][()]).reshape(-1)
    names = data.dtype.names or ()
    rows = []
    for r in data:
        row = {}
        for n in names:
            v = r[n]
            if isinstance(v, (bytes, str, np.bytes_, np.str_)):
                row[n] = text(v)
            elif np.issubdtype(type(v), np.integer):
                row[n] = int(v)
            else:
                row[n] = number(v)
        rows.append(row)
    return rows


def config_damping_threshold(config_yaml):
    """-zeta_s of a resolved case config (wing or section structural_damping; 0 for the
    `modal` damping model, which puts zeta_s into the eigenvalues). The resolved YAML is the
    engine's canonical output: one `structural_damping:` key per model."""
    if re.search(r"^\s*structural_damping_model:\s*modal\s*$", config_yaml, re.MULTILINE):
        return 0.0
    m = re.search(r"^\s+structural_damping:\s*([-+0-9.eE]+)\s*$", config_yaml, re.MULTILINE)
    return -float(m.group(1)) if m else 0.0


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


# ----------------------------------------------------------------------------------------------
# Decimation


def decimate_indices(n, columns, real_masks):
    """Indices of the airspeeds to keep: all of them up to MAX_POINTS_PER_CURVE; otherwise,
    per bucket of airspeeds (one pixel column), the first and last point, the extremes of every
    column, and both sides of every switch between a real and an oscillatory root."""
    if n <= MAX_POINTS_PER_CURVE:
        return np.arange(n)
    buckets = max(1, MAX_POINTS_PER_CURVE // (2 + 2 * len(columns)))
    keep = {0, n - 1}
    for mask in real_masks:
        switch = np.nonzero(mask[1:] != mask[:-1])[0]
        keep.update(switch.tolist())
        keep.update((switch + 1).tolist())
    edges = np.linspace(0, n, buckets + 1).astype(int)
    for a, b in zip(edges[:-1], edges[1:]):
        if b <= a:
            continue
        keep.update((a, b - 1))
        for col in columns:
            seg = col[a:b]
            finite = np.isfinite(seg)
            if finite.any():
                idx = np.nonzero(finite)[0]
                keep.add(a + int(idx[np.argmin(seg[finite])]))
                keep.add(a + int(idx[np.argmax(seg[finite])]))
    return np.array(sorted(keep))


def bits(mask):
    """A boolean vector as a '0'/'1' string (compact in JSON)."""
    return "".join("1" if b else "0" for b in np.asarray(mask, dtype=bool))


# ----------------------------------------------------------------------------------------------
# Outcomes derived from a case's crossings and min_damping tables


def derive_outcomes(labels, crossings, min_damping):
    """Per mode and for the whole case, from the tables the engine wrote (DESIGN.md section 3):
    first flutter onset (velocity, frequency, Mach, at_sweep_start), last flutter recovery,
    first divergence onset, last divergence recovery, least damping and where, required
    structural damping; and the case's first instability (any mode, flutter or divergence).
    Nothing is computed from the curves: every number is one the engine refined."""
    modes = {}
    for m in labels:
        modes[m] = {"flutter_onset": None, "flutter_onset_frequency": None,
                    "flutter_onset_mach": None, "flutter_onset_at_start": False,
                    "flutter_recovery": None, "divergence_onset": None,
                    "divergence_onset_at_start": False, "divergence_recovery": None,
                    "min_damping": None, "min_damping_velocity": None,
                    "required_damping": None, "n_crossings": 0}
    first = None
    for c in crossings:
        m, kind, v = c.get("mode", ""), c.get("kind", ""), c.get("velocity")
        if m not in modes or v is None:
            continue
        o = modes[m]
        o["n_crossings"] += 1
        at_start = bool(c.get("at_sweep_start", 0))
        if kind == "flutter_onset" and (o["flutter_onset"] is None or v < o["flutter_onset"]):
            o.update(flutter_onset=v, flutter_onset_frequency=c.get("frequency"),
                     flutter_onset_mach=c.get("mach"), flutter_onset_at_start=at_start)
        elif kind == "flutter_recovery" and (o["flutter_recovery"] is None
                                             or v > o["flutter_recovery"]):
            o["flutter_recovery"] = v
        elif kind == "divergence_onset" and (o["divergence_onset"] is None
                                             or v < o["divergence_onset"]):
            o.update(divergence_onset=v, divergence_onset_at_start=at_start)
        elif kind == "divergence_recovery" and (o["divergence_recovery"] is None
                                                or v > o["divergence_recovery"]):
            o["divergence_recovery"] = v
        if kind.endswith("_onset") and (first is None or v < first["velocity"]):
            first = {"velocity": v, "mode": m, "kind": kind.split("_")[0],
                     "frequency": c.get("frequency"), "mach": c.get("mach"),
                     "at_sweep_start": at_start}
    for row in min_damping:
        m = row.get("mode", "")
        if m in modes:
            modes[m].update(min_damping=row.get("damping"),
                            min_damping_velocity=row.get("velocity"),
                            required_damping=row.get("required_structural_damping"))
    return {"first": first, "modes": modes}


# ----------------------------------------------------------------------------------------------
# Hooks for datasets later schema versions add (render only when present)


def read_mode_shapes(group):
    """The mode at each crossing (DESIGN.md section 5, /cases/<id>/crossing_modes/<n>/; written
    since the design-space issue, item 6): attributes crossing, mode, kind, velocity,
    eigenvalue_real/imag, residual, semichord, rigid_body_known (and rigid_body_note), for an
    aircraft fuselage_plunge/pitch_amplitude/phase; datasets `station` [nS], `bending_amplitude`
    (w/b), `bending_phase` [deg], `twist_amplitude` [rad], `twist_phase` [deg] and the table
    `participation` (mode, participation, amplitude, phase). In crossing order; [] when absent."""
    if "crossing_modes" not in group:
        return []
    shapes = []
    for sub in group["crossing_modes"].values():
        if not isinstance(sub, h5py.Group):
            continue
        a = sub.attrs
        shape = {"crossing": int(a.get("crossing", len(shapes))),
                 "mode": text(a.get("mode", "")), "kind": text(a.get("kind", "")),
                 "velocity": number(a.get("velocity", float("nan"))),
                 "eigenvalue": [number(a.get("eigenvalue_real", float("nan"))),
                                number(a.get("eigenvalue_imag", float("nan")))],
                 "rigid_body_known": bool(a.get("rigid_body_known", 1)),
                 "rigid_body_note": text(a.get("rigid_body_note", "")),
                 "fixture": text(a.get("fixture", ""))}
        for name in ("fuselage_plunge_amplitude", "fuselage_plunge_phase",
                     "fuselage_pitch_amplitude", "fuselage_pitch_phase"):
            if name in a:
                shape[name] = number(a[name])
        for name in ("station", "bending_amplitude", "bending_phase", "twist_amplitude",
                     "twist_phase"):
            if name in sub:
                shape[name] = numbers(sub[name][()])
                shape[name + "_units"] = text(sub[name].attrs.get("units", ""))
        shape["participation"] = table_rows(sub, "participation")
        if "station" in shape:
            shapes.append(shape)
    shapes.sort(key=lambda x: x["crossing"])
    return shapes


def read_sensitivities(group):
    """Sensitivities of the case's outcomes (the sensitivities issue adds them; none of the
    result files written today do). Expected: a compound table `sensitivities` with columns
    parameter, quantity, mode, value and normalised (theta/y dy/dtheta). Returns [] when absent."""
    return table_rows(group, "sensitivities")


def outcomes_from_tables(f):
    """The outcome table of the page from the study-level tables /study/outcomes/modes and
    /study/outcomes/cases (docs/OUTCOMES.md), which the engine computed from the cases: case id
    -> {"first": ..., "modes": {mode: ...}} in the form of derive_outcomes (plus the EAS
    columns). None when the file has no such tables (files written before them)."""
    if "study/outcomes/modes" not in f or "study/outcomes/cases" not in f:
        return None
    flag = lambda x: bool(x) if x is not None else False  # NaN (no event) reads as None
    out = {}
    for r in table_rows(f["study/outcomes"], "cases"):
        kind = r.get("first_instability_kind") or ""
        first = None
        if kind.endswith("_onset"):
            first = {"velocity": r.get("first_instability_tas"),
                     "velocity_eas": r.get("first_instability_eas"),
                     "mode": r.get("first_instability_mode"), "kind": kind.split("_")[0],
                     "frequency": r.get("first_instability_frequency"),
                     "mach": r.get("first_instability_mach"),
                     "at_sweep_start": flag(r.get("first_instability_at_sweep_start"))}
        out[r.get("case_id")] = {"first": first, "modes": {}}
    for r in table_rows(f["study/outcomes"], "modes"):
        entry = out.setdefault(r.get("case_id"), {"first": None, "modes": {}})
        entry["modes"][r.get("mode")] = {
            "flutter_onset": r.get("flutter_onset_tas"),
            "flutter_onset_eas": r.get("flutter_onset_eas"),
            "flutter_onset_frequency": r.get("flutter_onset_frequency"),
            "flutter_onset_mach": r.get("flutter_onset_mach"),
            "flutter_onset_at_start": flag(r.get("flutter_onset_at_sweep_start")),
            "flutter_recovery": r.get("flutter_recovery_tas"),
            "divergence_onset": r.get("divergence_onset_tas"),
            "divergence_onset_eas": r.get("divergence_onset_eas"),
            "divergence_onset_at_start": flag(r.get("divergence_onset_at_sweep_start")),
            "divergence_recovery": r.get("divergence_recovery_tas"),
            "min_damping": r.get("min_damping"),
            "min_damping_velocity": r.get("min_damping_tas"),
            "required_damping": r.get("required_structural_damping")}
    return out


def read_study_outcomes(f):
    """The study-level outcome table, when the file holds it (the design-space issue adds
    /study/outcomes). Returned as raw rows for the page to show instead of the derived table;
    None when absent, and then the page derives its table from the per-case tables."""
    if "study" in f and "outcomes" in f["study"]:
        outcomes = f["study"]["outcomes"]
        if isinstance(outcomes, h5py.Group):  # docs/OUTCOMES.md: one table per case and mode
            return table_rows(outcomes, "modes")
        return table_rows(f["study"], "outcomes")
    return None


# ----------------------------------------------------------------------------------------------
# The page data


def read_case(group, row, swept):
    cid = text(group.attrs.get("id", group.name.rsplit("/", 1)[-1]))
    case = {"id": cid, "index": int(group.attrs.get("index", row)),
            "status": text(group.attrs.get("status", "ok")),
            "message": text(group.attrs.get("message", "")),
            "key": text(group.attrs.get("key", "")),
            "units": text(group.attrs.get("units", "US")),
            "params": {s["key"]: s["values"][row] for s in swept},
            "param_text": {s["key"]: s["text"][row] for s in swept},
            "config_yaml": text(group["config_yaml"][()]) if "config_yaml" in group else "",
            "notes": texts(group["notes"][()]) if "notes" in group else []}
    labels = texts(group["mode_label"][()]) if "mode_label" in group else []
    case["labels"] = labels
    case["natural_frequency"] = (numbers(group["natural_frequency"][()], None)
                                 if "natural_frequency" in group else [])
    case["crossings"] = table_rows(group, "crossings")
    case["min_damping"] = table_rows(group, "min_damping")
    case["damping_threshold"] = config_damping_threshold(case["config_yaml"])
    for c in case["crossings"]:
        if c.get("kind", "").startswith("flutter") and c.get("damping_threshold") is not None:
            case["damping_threshold"] = c["damping_threshold"]
            break
    case["outcomes"] = derive_outcomes(labels, case["crossings"], case["min_damping"])
    case["curves"] = []
    case["mode_shapes"] = read_mode_shapes(group)
    case["sensitivities"] = read_sensitivities(group)
    if case["status"] == "failed" or "velocity" not in group or not labels:
        return case
    velocity = np.asarray(group["velocity"][()], dtype=float).reshape(-1)
    n_v, n_m = velocity.size, len(labels)
    damping = np.asarray(group["damping"][()], dtype=float)
    frequency = np.asarray(group["frequency"][()], dtype=float)
    if damping.shape != (n_v, n_m) or frequency.shape != (n_v, n_m):
        raise InputError(f"case '{cid}': damping {list(damping.shape)} / frequency "
                         f"{list(frequency.shape)} do not match [{n_v} airspeeds, {n_m} modes]")
    eig = as_complex(group["eigenvalue"][()]) if "eigenvalue" in group else None
    if eig is None or eig.shape != (n_v, n_m):
        raise InputError(f"case '{cid}': no eigenvalue dataset of shape [{n_v}, {n_m}]")
    mach = (np.asarray(group["mach"][()], dtype=float).reshape(-1) if "mach" in group
            else np.full(n_v, np.nan))
    flagged = (np.asarray(group["tracking_flagged"][()]) != 0
               if "tracking_flagged" in group and group["tracking_flagged"].shape == (n_v, n_m)
               else np.zeros((n_v, n_m), dtype=bool))
    real = eig.imag == 0.0
    case["n_velocity"] = n_v
    # Once per case; each curve holds its values at these airspeeds (or at `index`).
    case["velocity"] = numbers(velocity)
    case["mach"] = numbers(mach, 5)
    for j, label in enumerate(labels):
        keep = decimate_indices(n_v, [damping[:, j], frequency[:, j]], [real[:, j]])
        curve = {"mode": label,
                 "damping": numbers(damping[keep, j]), "frequency": numbers(frequency[keep, j]),
                 "re": numbers(eig.real[keep, j]),
                 "real": bits(real[keep, j]), "flagged": bits(flagged[keep, j])}
        if keep.size < n_v:  # decimated: the airspeeds kept, as indices into the case's
            curve["index"] = keep.tolist()
        if not np.array_equal(eig.imag[keep, j], frequency[keep, j]):
            curve["im"] = numbers(eig.imag[keep, j])  # else Im p is the frequency
        case["curves"].append(curve)
    return case


def read_swept(st, n_rows):
    """[(key, values, numeric)] of /study: values as numbers (numeric datasets) or texts."""
    keys = st.attrs.get("swept_keys")
    keys = [] if keys is None else texts(keys)
    swept = []
    for k in keys:
        if k not in st:
            continue
        ds = st[k]
        if np.issubdtype(ds.dtype, np.number):
            values = numbers(ds[()], None)
            shown = texts(ds.attrs["yaml_text"]) if "yaml_text" in ds.attrs else \
                [f"{v:g}" for v in values]
            swept.append({"key": k, "values": values, "text": shown, "numeric": True})
        else:
            vals = texts(ds[()])
            swept.append({"key": k, "values": vals, "text": vals, "numeric": False})
    return [s for s in swept if len(s["values"]) == n_rows]


def read_result(path):
    """The page data of a result file; InputError if it is not a readable ccflutter result."""
    path = pathlib.Path(path)
    if not path.is_file():
        raise InputError(f"{path}: no such file")
    try:
        f = h5py.File(path, "r")
    except (OSError, ValueError) as e:
        raise InputError(f"{path}: cannot open as HDF5: {e}") from None
    with f:
        try:
            schema = text(f.attrs.get("schema", ""))
            if schema != "ccflutter":
                raise InputError(f"{path}: not a ccflutter result file "
                                 f"(schema '{schema or 'missing'}')")
            version = text(f.attrs.get("schema_version", ""))
            if not version.startswith("1."):
                raise InputError(f"{path}: unsupported schema_version '{version}'")
            if "cases" not in f:
                raise InputError(f"{path}: no /cases group")
            study_yaml = (text(f["provenance/study_yaml"][()])
                          if "provenance/study_yaml" in f else "")
            attrs = {k: (text(v) if isinstance(v, (bytes, str, np.bytes_, np.str_))
                         else v.item() if hasattr(v, "item") and np.ndim(v) == 0 else texts(v))
                     for k, v in f.attrs.items()}
            ids = texts(f["study/case_id"][()]) if "study/case_id" in f else []
            swept = read_swept(f["study"], len(ids)) if "study" in f else []
            rows = {cid: r for r, cid in enumerate(ids)}
            groups = [g for g in f["cases"].values() if isinstance(g, h5py.Group)]
            groups.sort(key=lambda g: int(g.attrs.get("index", 0)))
            cases = []
            for i, g in enumerate(groups):
                cid = text(g.attrs.get("id", g.name.rsplit("/", 1)[-1]))
                cases.append(read_case(g, rows.get(cid, i), swept))
            study_outcomes = read_study_outcomes(f)
            from_tables = outcomes_from_tables(f)
            if from_tables is not None:  # the engine's study-level table, where it exists
                for case in cases:
                    if case["id"] in from_tables and case["status"] == "ok":
                        case["outcomes"] = from_tables[case["id"]]
        except InputError:
            raise
        except (OSError, KeyError, ValueError, TypeError, IndexError) as e:
            raise InputError(f"{path}: cannot read result file: {e}") from None
    unit_system = cases[0]["units"] if cases else "US"
    units = {"velocity": "ft/s" if unit_system == "US" else "m/s", "frequency": "rad/s",
             "eigenvalue": "rad/s", "damping": "1"}
    param_units = PARAMETER_UNITS.get(unit_system, {})
    for s in swept:
        s["unit"] = param_units.get(s["key"], "")
    name = attrs.get("study_name") or path.stem
    return {"schema": PAGE_SCHEMA, "version": PAGE_VERSION,
            "study": {"name": name, "description": study_description(study_yaml),
                      "file": path.name, "study_yaml": study_yaml, "attrs": attrs},
            "units": units, "swept": swept, "cases": cases,
            "study_outcomes": study_outcomes,
            "outcome_source": ("/study/outcomes/modes and /study/outcomes/cases (computed by the "
                               "engine)" if from_tables is not None else
                               "derived by explore.py from each case's crossings and "
                               "min_damping tables")}


# ----------------------------------------------------------------------------------------------
# Writing


def script_safe(source):
    """JavaScript that cannot end the <script> element it is inlined in (inside a string or a
    regular expression, \\/ is / and \\! is !)."""
    return source.replace("</script", "<\\/script").replace("<!--", "<\\!--")


def json_safe(payload):
    """JSON that cannot end its <script> element: every < is written \\u003c (only strings
    hold one, and JSON.parse reads it back as <)."""
    return payload.replace("<", "\\u003c")


def read_asset(path, hint):
    try:
        return path.read_text(encoding="utf-8")
    except OSError as e:
        raise InputError(f"{path}: {e.strerror}; {hint}") from None


def render_page(data, uplot_dir):
    template = read_asset(ASSETS / "page.html", "the explorer's template is missing")
    css = read_asset(ASSETS / "explorer.css", "the explorer's stylesheet is missing")
    app = read_asset(ASSETS / "explorer.js", "the explorer's script is missing")
    hint = "install the npm packages with `make deps` (npm ci)"
    uplot = read_asset(uplot_dir / "uPlot.iife.min.js", hint)
    uplot_css = read_asset(uplot_dir / "uPlot.min.css", hint)
    payload = json.dumps(data, separators=(",", ":"), allow_nan=False, ensure_ascii=False)
    parts = {"{{TITLE}}": html.escape(f"{data['study']['name']}: ccflutter explorer"),
             "{{CSS}}": css, "{{UPLOT_CSS}}": uplot_css, "{{UPLOT}}": script_safe(uplot),
             "{{DATA}}": json_safe(payload), "{{APP}}": script_safe(app)}
    # One pass, so that a placeholder inside the inlined text is never replaced again.
    return re.sub("|".join(re.escape(k) for k in parts), lambda m: parts[m.group(0)], template)


def write_atomic(path, content):
    """Write to a temporary file in the same folder, then rename (never a truncated page)."""
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as out:
            out.write(content)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def first_instability_text(data):
    """One line for the index: the lowest first-instability speed over the cases."""
    firsts = [(c["outcomes"]["first"], c["id"]) for c in data["cases"]
              if c["outcomes"]["first"] is not None]
    n_failed = sum(c["status"] == "failed" for c in data["cases"])
    if not firsts:
        line = "no instability in any case's sweep"
    else:
        f, cid = min(firsts, key=lambda fc: fc[0]["velocity"])
        where = "at the sweep start" if f["at_sweep_start"] else \
            f"at {f['velocity']:.1f} {data['units']['velocity']}"
        line = (f"{len(firsts)} of {len(data['cases'])} cases go unstable; lowest: "
                f"{f['mode']} {f['kind']} {where} ({cid})")
    return line + (f"; {n_failed} failed" if n_failed else "")


def render_index(entries, report):
    """results/index.html: a link to every study page and to the claim report."""
    rows = []
    for page, data in entries:
        s = data["study"]
        rows.append(
            "<tr><td><a href=\"{href}\">{name}</a></td><td>{desc}</td><td class=num>{n}</td>"
            "<td>{first}</td></tr>".format(
                href=html.escape(page), name=html.escape(s["name"]),
                desc=html.escape(s["description"]), n=len(data["cases"]),
                first=html.escape(first_instability_text(data))))
    report_link = (f"<p>Claim report: <a href=\"{html.escape(report)}\">{html.escape(report)}</a>"
                   " (the paper's claims R1-R11, judged from these result files).</p>"
                   if report else "")
    version = entries[0][1]["study"]["attrs"].get("software_version", "") if entries else ""
    commit = entries[0][1]["study"]["attrs"].get("git_commit", "") if entries else ""
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta http-equiv="Content-Security-Policy" content="default-src 'none'; style-src 'unsafe-inline'">
<title>ccflutter results</title>
<style>body{{font:14px/1.4 system-ui,sans-serif;margin:1.5em;color:#222}}
table{{border-collapse:collapse}}td,th{{border-bottom:1px solid #ddd;padding:4px 10px;
text-align:left;vertical-align:top}}th{{background:#f3f3f3}}.num{{text-align:right}}</style>
</head><body>
<h1>ccflutter results</h1>
<p>One explorer page per study (open in a browser; works offline). ccflutter
{html.escape(str(version))}, commit <code>{html.escape(str(commit))}</code>.</p>
{report_link}
<table><thead><tr><th>study</th><th>description</th><th>cases</th><th>first instability</th>
</tr></thead><tbody>
{chr(10).join(rows)}
</tbody></table>
</body></html>
"""


def parse_args(argv):
    p = argparse.ArgumentParser(
        description="Write a self-contained HTML explorer page per ccflutter result file.")
    p.add_argument("results", nargs="+", metavar="RESULT.h5", help="ccflutter result files")
    p.add_argument("-o", "--output", metavar="PAGE.html",
                   help="the page of a single result file (default: RESULT.html beside it)")
    p.add_argument("-d", "--outdir", metavar="DIR", help="write DIR/<stem>.html per result file")
    p.add_argument("--index", metavar="INDEX.html",
                   help="write an index linking the pages <stem>.html beside INDEX.html "
                        "(the pages themselves are not written)")
    p.add_argument("--report", metavar="FILE",
                   help="with --index: the claim report to link (relative to the index)")
    p.add_argument("--uplot", metavar="DIR", default=str(UPLOT),
                   help="folder of uPlot.iife.min.js and uPlot.min.css to inline "
                        "(default: %(default)s)")
    args = p.parse_args(argv)
    if args.output and (len(args.results) != 1 or args.outdir or args.index):
        p.error("-o takes one result file and no -d/--index")
    return args


def main(argv=None) -> int:
    args = parse_args(argv)
    if h5py is None:
        print("error: h5py/numpy are not available (run with /usr/bin/python3)", file=sys.stderr)
        return 2
    status = 0
    entries = []
    for result in args.results:
        try:
            data = read_result(result)
            if args.index:
                entries.append((pathlib.Path(result).stem + ".html", data))
                continue
            page = (pathlib.Path(args.output) if args.output else
                    pathlib.Path(args.outdir) / (pathlib.Path(result).stem + ".html")
                    if args.outdir else pathlib.Path(result).with_suffix(".html"))
            write_atomic(page, render_page(data, pathlib.Path(args.uplot)))
            print(f"wrote {page} ({page.stat().st_size / 1e6:.2f} MB)")
        except InputError as e:
            print(f"error: {e}", file=sys.stderr)
            status = max(status, 2)
        except OSError as e:
            print(f"error: cannot write the page of {result}: {e}", file=sys.stderr)
            status = 3
    if args.index:
        try:
            write_atomic(args.index, render_index(entries, args.report))
            print(f"wrote {args.index} ({len(entries)} studies)")
        except OSError as e:
            print(f"error: cannot write {args.index}: {e}", file=sys.stderr)
            status = 3
    return status


if __name__ == "__main__":
    sys.exit(main())

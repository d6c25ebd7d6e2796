#!/usr/bin/python3
"""Generate results/REPORT.md from the HDF5 result files of the paper studies alone.

The claims R1-R11 of Haas & Chopra (docs/PAPER_RESULTS.md) are data (scripts/claims.yaml): each
claim is a set of checks, each check a metric computed here from the result files, a comparison
with a threshold, and the threshold's source (the paper's words, quoted, and what is assumed in
reading them). One rule turns check results into a verdict for every claim (verdict()); reasons
are printed only where a computed diagnostic supports them; cases with flagged tracking, notes
(clamped table lookups, incompressible fallback, large residuals, solver fallbacks) or another
build's provenance are named with their effect on the verdicts.

Run with Debian's /usr/bin/python3 (h5py, numpy, yaml):
    /usr/bin/python3 scripts/make_report.py --results results --plots results/plots -o results/REPORT.md
Exit codes: 0 report written (whatever the verdicts), 2 unusable claims file or arguments.
"""

import argparse
import json
import math
import os
import sys

import h5py
import numpy as np
import yaml

REPRODUCED, PARTLY, NOT_REPRODUCED, NO_DATA = "reproduced", "partly", "not reproduced", "no data"
VERDICTS = (REPRODUCED, PARTLY, NOT_REPRODUCED, NO_DATA)
PASS, FAIL = "pass", "fail"
FT_PER_M = 1.0 / 0.3048
HERE = os.path.dirname(os.path.abspath(__file__))


class NoData(Exception):
    """A metric cannot be computed: a file or case is missing, failed or unreadable."""


def text(x):
    return x.decode() if isinstance(x, bytes) else str(x)


# ---- result files ----------------------------------------------------------------------------

class Case:
    """One case of a result file. Velocities are converted to ft/s (the claims' unit)."""

    def __init__(self, study, group):
        a = group.attrs
        self.study = study
        self.id = text(a["id"])
        self.status = text(a.get("status", "ok"))
        self.message = text(a.get("message", ""))
        self.units = text(a.get("units", "US"))
        self.software_version = text(a.get("software_version", study.version))
        self.git_commit = text(a.get("git_commit", study.commit))
        self.config_yaml = text(group["config_yaml"][()]) if "config_yaml" in group else ""
        scale = FT_PER_M if self.units == "SI" else 1.0
        self.velocity = np.asarray(group["velocity"][()], dtype=float) * scale
        self.mach = np.asarray(group["mach"][()], dtype=float) if "mach" in group else np.zeros(0)
        self.labels = [text(x) for x in group["mode_label"][()]]
        self.natural = np.asarray(group["natural_frequency"][()], dtype=float)
        self.damping = np.asarray(group["damping"][()], dtype=float)
        self.frequency = np.asarray(group["frequency"][()], dtype=float)
        self.eigenvalue = group["eigenvalue"][()]
        self.flagged = np.asarray(group["tracking_flagged"][()]) if "tracking_flagged" in group else None
        self.notes = [text(n) for n in group["notes"][()]] if "notes" in group else []
        # Continuation steps where Newton on T(p) failed or was not acceptable and the full
        # state-matrix eigensolver gave the roots (solver fallback; absent in older files).
        self.eigen_steps = int(a.get("solver_eigen_steps", 0))
        self.crossings = [
            dict(mode=text(r["mode"]), kind=text(r["kind"]), velocity=float(r["velocity"]) * scale,
                 frequency=float(r["frequency"]), at_start=bool(r["at_sweep_start"]))
            for r in group["crossings"][()]]
        self.min_damping = {
            text(r["mode"]): dict(damping=float(r["damping"]), velocity=float(r["velocity"]) * scale,
                                  required=float(r["required_structural_damping"]))
            for r in group["min_damping"][()]}

    @property
    def name(self):
        return "%s/%s" % (self.study.name, self.id)

    def ok(self):
        return self.status == "ok"

    def column(self, mode):
        if mode not in self.labels:
            raise NoData("%s has no mode %s (modes %s)" % (self.name, mode, ", ".join(self.labels)))
        return self.labels.index(mode)

    def required(self, mode):
        return self.mode_row(mode)["required"]

    def least(self, mode):
        return self.mode_row(mode)["damping"]

    def mode_row(self, mode):
        if mode not in self.min_damping:
            raise NoData("%s has no least-damping row for %s" % (self.name, mode))
        return self.min_damping[mode]

    def find(self, mode, kind):
        return [c for c in self.crossings if c["mode"] == mode and c["kind"] == kind]

    def span(self):
        return "%.0f-%.0f ft/s" % (self.velocity[0], self.velocity[-1])

    def flags(self, modes):
        """What makes this case's numbers less certain: tracking flagged for `modes`, notes."""
        out = []
        if self.flagged is not None and self.flagged.size:
            for mode in modes:
                if mode in self.labels:
                    k = np.nonzero(self.flagged[:, self.labels.index(mode)])[0]
                    if k.size:
                        out.append("%s tracking ambiguous at %d airspeed(s), %s to %s (tracking_flagged)"
                                   % (mode, k.size, fv(self.velocity[k[0]]), fv(self.velocity[k[-1]])))
        out += ["note: " + n for n in self.notes]
        if self.eigen_steps > 0:
            out.append("solver fallback: %d continuation step(s) solved by the full eigensolver "
                       "(solver_eigen_steps)" % self.eigen_steps)
        return out


class Study:
    def __init__(self, path):
        self.path = path
        self.name = os.path.splitext(os.path.basename(path))[0]
        with h5py.File(path, "r") as f:
            a = f.attrs
            self.complete = bool(a.get("complete", 0))
            self.version = text(a.get("software_version", "?"))
            self.commit = text(a.get("git_commit", "?"))
            self.created = text(a.get("created_utc", "?"))
            self.n_cases = int(a.get("n_cases", 0))
            self.cases = {}
            for key in f["cases"]:
                c = Case(self, f["cases"][key])
                self.cases[c.id] = c


class Results:
    """The <study>.h5 files of a folder; unreadable ones are kept with their error."""

    def __init__(self, folder):
        self.folder = folder
        self.studies, self.errors = {}, {}
        names = sorted(os.listdir(folder)) if os.path.isdir(folder) else []
        for f in names:
            if not f.endswith(".h5"):
                continue
            path = os.path.join(folder, f)
            try:
                st = Study(path)
                self.studies[st.name] = st
            except (OSError, KeyError, ValueError, TypeError) as e:
                self.errors[os.path.splitext(f)[0]] = "%s: %s" % (path, e)

    def study(self, name):
        if name in self.studies:
            return self.studies[name]
        if name in self.errors:
            raise NoData("unreadable result file %s" % self.errors[name])
        raise NoData("no result file %s" % os.path.join(self.folder, name + ".h5"))


# ---- metrics ---------------------------------------------------------------------------------

def fv(v):
    return "%.0f ft/s" % v


def short_commit(commit):
    """The first 12 hex digits, keeping a "-dirty" mark."""
    return commit[:12] + ("-dirty" if commit.endswith("-dirty") and len(commit) > 12 else "")


def fz(z):
    return "%.4f" % z


FORMATS = {
    "velocity": lambda x: "%.0f ft/s" % x,
    "damping": lambda x: "%.4f" % x,
    "ratio": lambda x: "%.3f" % x,
    "percent": lambda x: "%+.1f %%" % (100 * x),   # a signed change
    "fraction": lambda x: "%.1f %%" % (100 * x),   # a size: reduction, absolute change
    "count": lambda x: "%d" % x,
    "label": str,
    "bool": lambda x: "yes" if x else "no",
}


class Metric:
    """A computed value (None: the event does not occur), its unit and the evidence text."""

    def __init__(self, value, unit, evidence):
        self.value, self.unit, self.evidence = value, unit, evidence

    def shown(self):
        if self.value is None:
            return "none"
        if isinstance(self.value, float) and math.isinf(self.value):
            return "never"
        return FORMATS[self.unit](self.value)


class Context:
    """Access to the results for one check; records every case (and modes) it used."""

    def __init__(self, results):
        self.results = results
        self.used = []  # (Case, modes)

    def case(self, ref, modes=()):
        """`ref`: {study, case}; the case may be omitted for a one-case study."""
        st = self.results.study(ref["study"])
        cid = ref.get("case")
        if cid is None:
            if len(st.cases) != 1:
                raise NoData("%s holds %d cases; the claim names none" % (st.name, len(st.cases)))
            cid = next(iter(st.cases))
        if cid not in st.cases:
            raise NoData("no case %s in %s%s" % (cid, st.name, "" if st.complete else " (incomplete file)"))
        c = st.cases[cid]
        if not c.ok():
            raise NoData("case %s failed: %s" % (c.name, c.message))
        self.used.append((c, tuple(modes) or tuple(c.labels)))
        return c


def ref_of(args, key=None):
    r = args[key] if key else args
    return {"study": r["study"], "case": r.get("case")}


def interp_onto(case, ref_case, values_ref):
    """Reference values at the case's airspeeds inside both sweeps (mask, values)."""
    v, vr = case.velocity, ref_case.velocity
    mask = (v >= vr[0]) & (v <= vr[-1])
    if not mask.any():
        raise NoData("%s and %s share no airspeed range" % (case.name, ref_case.name))
    return mask, np.interp(v[mask], vr, values_ref)


def m_least_damping(ctx, a):
    c = ctx.case(ref_of(a))
    modes = a.get("modes") or list(c.min_damping)
    rows = [(m, c.least(m)) for m in modes]
    worst = min(rows, key=lambda r: r[1])
    ev = "%s: least damping %s over %s; crossings: %s" % (
        c.name, ", ".join("%s %s" % (m, fz(z)) for m, z in rows), c.span(), crossing_list(c))
    return Metric(worst[1], "damping", ev)


def m_damping_at(ctx, a):
    c = ctx.case(ref_of(a), [a["mode"]])
    k = 0 if a.get("at", "first") == "first" else -1
    z = c.damping[k, c.column(a["mode"])]
    value = abs(z) if a.get("absolute") else z
    return Metric(float(value), "damping", "%s: %s damping %s at %s" % (c.name, a["mode"], fz(z), fv(c.velocity[k])))


def m_damping_change(ctx, a):
    c = ctx.case(ref_of(a), [a["mode"]])
    z = c.damping[:, c.column(a["mode"])]
    return Metric(float(z[-1] - z[0]), "damping", "%s: %s damping %s at %s, %s at %s"
                  % (c.name, a["mode"], fz(z[0]), fv(c.velocity[0]), fz(z[-1]), fv(c.velocity[-1])))


def m_frequency_ratio(ctx, a):
    c = ctx.case(ref_of(a), [a["mode"], a["over"]])
    num = np.abs(c.frequency[:, c.column(a["mode"])])
    den = np.abs(c.frequency[:, c.column(a["over"])])
    ok = den > 0
    if not ok.any():
        raise NoData("%s: %s is never oscillatory" % (c.name, a["over"]))
    r = num[ok] / den[ok]
    k = int(np.argmin(r))
    return Metric(float(r[k]), "ratio", "%s: %s/%s frequency ratio %.2f at least (at %s), over %s"
                  % (c.name, a["mode"], a["over"], r[k], fv(c.velocity[ok][k]), c.span()))


def m_frequency_change(ctx, a):
    c = ctx.case(ref_of(a), [a["mode"]])
    w = np.abs(c.frequency[:, c.column(a["mode"])])
    return Metric(float(w[-1] - w[0]), "ratio", "%s: %s frequency %.2f rad/s at %s, %.2f rad/s at %s"
                  % (c.name, a["mode"], w[0], fv(c.velocity[0]), w[-1], fv(c.velocity[-1])))


def crossing_list(c, mode=None):
    parts = []
    for x in c.crossings:
        if mode is not None and x["mode"] != mode:
            continue
        where = "from the start (%s)" % fv(x["velocity"]) if x["at_start"] else fv(x["velocity"])
        parts.append("%s%s %s" % ("" if mode else x["mode"] + " ", x["kind"].replace("_", " "), where))
    return ", ".join(parts) if parts else "none in %s" % c.span()


def m_crossing_at_start(ctx, a):
    c = ctx.case(ref_of(a), [a["mode"]])
    hit = any(x["at_start"] for x in c.find(a["mode"], a["crossing"]))
    return Metric(hit, "bool", "%s: %s crossings: %s" % (c.name, a["mode"], crossing_list(c, a["mode"])))


def m_first_crossing(ctx, a):
    c = ctx.case(ref_of(a), [a["mode"]])
    found = [x for x in c.find(a["mode"], a["crossing"]) if not x["at_start"]]
    value = found[0]["velocity"] if found else None
    return Metric(value, "velocity", "%s: %s crossings: %s" % (c.name, a["mode"], crossing_list(c, a["mode"])))


def m_max_damping_difference(ctx, a):
    c = ctx.case(ref_of(a), [a["mode"]])
    r = ctx.case(ref_of(a, "reference"), [a["mode"]])
    mask, zr = interp_onto(c, r, r.damping[:, r.column(a["mode"])])
    d = np.abs(c.damping[mask, c.column(a["mode"])] - zr)
    k = int(np.argmax(d))
    return Metric(float(d[k]), "damping", "%s against %s: %s damping differs by at most %s (at %s)"
                  % (c.name, r.name, a["mode"], fz(d[k]), fv(c.velocity[mask][k])))


def frequency_changes(c, r, mode):
    """Relative change of |frequency| of `mode` from r to c at c's airspeeds (both oscillatory)."""
    mask, wr = interp_onto(c, r, np.abs(r.frequency[:, r.column(mode)]))
    w = np.abs(c.frequency[mask, c.column(mode)])
    ok = (w > 0) & (wr > 0)
    return c.velocity[mask][ok], w[ok] / wr[ok] - 1


def m_max_frequency_change(ctx, a):
    c = ctx.case(ref_of(a), a["modes"])
    r = ctx.case(ref_of(a, "reference"), a["modes"])
    worst, parts = None, []
    for mode in a["modes"]:
        v, ch = frequency_changes(c, r, mode)
        if not ch.size:
            raise NoData("%s: %s never oscillatory in both files" % (c.name, mode))
        k = int(np.argmax(np.abs(ch)))
        parts.append("%s %+.1f %% at %s" % (mode, 100 * ch[k], fv(v[k])))
        if worst is None or abs(ch[k]) > worst:
            worst = abs(ch[k])
    return Metric(float(worst), "fraction", "%s against %s: largest frequency change %s"
                  % (c.name, r.name, "; ".join(parts)))


def bff_onsets(c, limit):
    """Body-freedom flutter (the short period coupling with the first bending mode): flutter
    onsets of SP or 1B after the first airspeed at most `limit` x the 1B natural frequency."""
    w1b = c.natural[c.column("1B")]
    return [x for x in c.crossings if x["kind"] == "flutter_onset" and not x["at_start"]
            and x["mode"] in ("SP", "1B") and abs(x["frequency"]) <= limit * w1b]


def m_bff_onset(ctx, a):
    c = ctx.case(ref_of(a), ["SP", "1B"])
    on = bff_onsets(c, a["frequency_limit"])
    w1b = c.natural[c.column("1B")]
    if on:
        x = on[0]
        ev = "%s: %s flutter onset at %s, %.2f rad/s (%.2f x the 1B natural frequency)" % (
            c.name, x["mode"], fv(x["velocity"]), x["frequency"], abs(x["frequency"]) / w1b)
    else:
        ev = "%s: no SP or 1B flutter onset at most %.2f x the 1B natural frequency (%.2f rad/s) in %s; SP least damping %s at %s" % (
            c.name, a["frequency_limit"], w1b, c.span(), fz(c.least("SP")), fv(c.mode_row("SP")["velocity"]))
    return Metric(on[0]["velocity"] if on else None, "velocity", ev)


def m_first_instability(ctx, a):
    c = ctx.case(ref_of(a), [a["mode"]])
    on = [x["velocity"] for x in c.crossings if x["mode"] == a["mode"] and x["kind"].endswith("_onset")]
    ev = "%s: %s crossings: %s" % (c.name, a["mode"], crossing_list(c, a["mode"]))
    return Metric(min(on) if on else math.inf, "velocity", ev)


def m_other_crossings(ctx, a):
    c = ctx.case(ref_of(a), a["modes"])
    bff = bff_onsets(c, a["frequency_limit"])
    other = [x for x in c.crossings if x["mode"] in a["modes"] and x["kind"].endswith("_onset") and x not in bff]
    ev = "%s: %s" % (c.name, "; ".join("%s: %s" % (m, crossing_list(c, m)) for m in a["modes"]))
    return Metric(len(other), "count", ev)


def required_pair(ctx, a, b, mode):
    ca, cb = ctx.case(a, [mode]), ctx.case(b, [mode])
    ra, rb = ca.required(mode), cb.required(mode)
    if rb == 0:
        ratio = 1.0 if ra == 0 else math.inf
    else:
        ratio = ra / rb
    return ca, cb, ra, rb, ratio


def m_required(ctx, a):
    c = ctx.case(ref_of(a), [a["mode"]])
    return Metric(c.required(a["mode"]), "damping", "%s: required %s structural damping %s (least damping %s at %s)"
                  % (c.name, a["mode"], fz(c.required(a["mode"])), fz(c.least(a["mode"])), fv(c.mode_row(a["mode"])["velocity"])))


def m_required_ratio(ctx, a, kind="ratio"):
    ca, cb, ra, rb, ratio = required_pair(ctx, ref_of(a), ref_of(a, "reference"), a["mode"])
    if kind == "reduction":
        value, unit = 1 - ratio, "fraction"
    elif kind == "change":
        value, unit = (abs(ratio - 1), "fraction") if a.get("absolute") else (ratio - 1, "percent")
    else:
        value, unit = ratio, "ratio"
    ev = "required %s structural damping: %s %s, %s %s (ratio %.3f)" % (a["mode"], ca.name, fz(ra), cb.name, fz(rb), ratio)
    return Metric(value, unit, ev)


def m_weakest(ctx, a):
    st = a["study"]
    req = {label: ctx.case({"study": st, "case": cid}, [a["mode"]]).required(a["mode"])
           for label, cid in a["cases"].items()}
    label = min(req, key=req.get)
    ev = "%s: required %s structural damping %s" % (st, a["mode"], ", ".join("%s %s" % (k, fz(v)) for k, v in req.items()))
    return Metric(label, "label", ev)


def m_largest_required_ratio(ctx, a):
    parts, worst = [], None
    for x, y in a["pairs"]:
        ca, cb, ra, rb, ratio = required_pair(ctx, x, y, a["mode"])
        parts.append("%s %s / %s %s = %.3f" % (ca.name, fz(ra), cb.name, fz(rb), ratio))
        worst = ratio if worst is None else max(worst, ratio)
    return Metric(worst, "ratio", "required %s structural damping: %s" % (a["mode"], "; ".join(parts)))


def m_smallest_reduction(ctx, a):
    change, parts = {}, []
    for label, (x, y) in a["pairs"].items():
        _, _, ra, rb, ratio = required_pair(ctx, x, y, a["mode"])
        change[label] = abs(1 - ratio)
        parts.append("%s %+.0f %%" % (label, -100 * (1 - ratio)))
    label = min(change, key=change.get)
    return Metric(label, "label", "change of required %s damping: %s" % (a["mode"], ", ".join(parts)))


def m_decreasing(ctx, a):
    req = [ctx.case({"study": a["study"], "case": cid}, [a["mode"]]).required(a["mode"]) for cid in a["cases"]]
    ok = all(x > y for x, y in zip(req, req[1:]))
    return Metric(ok, "bool", "%s: required %s damping %s" % (
        a["study"], a["mode"], ", ".join("%s %s" % (c, fz(r)) for c, r in zip(a["cases"], req))))


def m_outside_count(ctx, a):
    n, parts = 0, []
    for cid, lower, upper in a["triples"]:
        r, lo, hi = (ctx.case({"study": a["study"], "case": x}, [a["mode"]]).required(a["mode"]) for x in (cid, lower, upper))
        inside = lo < r < hi
        n += 0 if inside else 1
        parts.append("%s %s %s (%s %s, %s %s)" % (cid, fz(r), "between" if inside else "NOT between", lower, fz(lo), upper, fz(hi)))
    return Metric(n, "count", "%s: required %s damping: %s" % (a["study"], a["mode"], "; ".join(parts)))


def m_max_relative_change(ctx, a):
    ref = ctx.case({"study": a["study"], "case": a["reference"]}, [a["mode"]]).required(a["mode"])
    ch = {cid: ctx.case({"study": a["study"], "case": cid}, [a["mode"]]).required(a["mode"]) / ref - 1
          if ref else math.inf for cid in a["cases"]}
    worst = max(abs(v) for v in ch.values())
    return Metric(worst, "fraction", "%s: required %s damping %s at %s; %s" % (
        a["study"], a["mode"], fz(ref), a["reference"], ", ".join("%s %+.1f %%" % (k, 100 * v) for k, v in ch.items())))


def m_not_weaker_count(ctx, a):
    ref = ctx.case({"study": a["study"], "case": a["reference"]}, [a["mode"]]).required(a["mode"])
    req = {cid: ctx.case({"study": a["study"], "case": cid}, [a["mode"]]).required(a["mode"]) for cid in a["cases"]}
    n = sum(1 for v in req.values() if not v < ref)
    return Metric(n, "count", "%s: required %s damping %s at %s; %s" % (
        a["study"], a["mode"], fz(ref), a["reference"], ", ".join("%s %s" % kv for kv in ((k, fz(v)) for k, v in req.items()))))


def short_period_state(c):
    static = any(x["at_start"] for x in c.find("SP", "divergence_onset"))
    dynamic = bool(c.find("SP", "flutter_onset"))
    return "statically unstable" if static else ("dynamically unstable" if dynamic else "stable")


def m_short_period(ctx, a):
    c = ctx.case(ref_of(a), ["SP"])
    return Metric(short_period_state(c), "label", "%s: SP crossings: %s" % (c.name, crossing_list(c, "SP")))


METRICS = {
    "least_damping": m_least_damping,            # min over modes of the least damping ratio
    "damping_at": m_damping_at,                  # damping of a mode at the first/last airspeed
    "damping_change": m_damping_change,          # damping at the last minus at the first airspeed
    "frequency_ratio": m_frequency_ratio,        # min over airspeeds of |w_mode| / |w_over|
    "frequency_change": m_frequency_change,      # |w| at the last minus at the first airspeed
    "crossing_at_start": m_crossing_at_start,    # a crossing of the kind at the first airspeed
    "first_crossing": m_first_crossing,          # airspeed of the first crossing of a kind after it
    "first_instability": m_first_instability,    # airspeed of a mode's first onset (inf: none)
    "max_damping_difference": m_max_damping_difference,  # max |zeta - zeta_ref| on common airspeeds
    "max_frequency_change": m_max_frequency_change,      # max |w/w_ref - 1| over modes, airspeeds
    "bff_onset": m_bff_onset,                    # first body-freedom-flutter onset (see bff_onsets)
    "other_crossings": m_other_crossings,        # onsets of the modes that are not BFF
    "required": m_required,                      # required structural damping of a mode
    "required_ratio": m_required_ratio,          # required damping / the reference's
    "required_reduction": lambda ctx, a: m_required_ratio(ctx, a, "reduction"),  # 1 - ratio
    "required_change": lambda ctx, a: m_required_ratio(ctx, a, "change"),        # ratio - 1
    "weakest": m_weakest,                        # label of the case with least required damping
    "largest_required_ratio": m_largest_required_ratio,  # max ratio over pairs
    "smallest_reduction": m_smallest_reduction,  # label of the pair with the smallest |1 - ratio|
    "decreasing": m_decreasing,                  # required damping strictly falls along the list
    "outside_count": m_outside_count,            # triples (case, lower, upper) not in order
    "max_relative_change": m_max_relative_change,  # max |req/req_ref - 1| over cases
    "not_weaker_count": m_not_weaker_count,      # cases with required damping >= the reference's
    "short_period": m_short_period,              # statically / dynamically unstable / stable
}


# ---- checks and verdicts ---------------------------------------------------------------------

def expectation_holds(value, expect):
    (op, bound), = expect.items()
    if op == "equals":
        return value == bound
    if value is None:
        return False
    if op == "between":
        return bound[0] <= value <= bound[1]
    return {"below": value < bound, "at_most": value <= bound,
            "above": value > bound, "at_least": value >= bound}[op]


def expectation_text(expect, unit):
    (op, bound), = expect.items()
    f = FORMATS.get(unit, str)
    if op == "between":
        return "%s to %s" % (f(bound[0]), f(bound[1]))
    if op == "equals":
        return f(bound) if unit in ("bool", "count") else str(bound)
    return "%s %s" % ({"below": "<", "at_most": "<=", "above": ">", "at_least": ">="}[op], f(bound))


class CheckResult:
    def __init__(self, spec, status, metric=None, reason="", used=()):
        self.spec, self.status, self.metric, self.reason = spec, status, metric, reason
        self.name, self.core = spec["name"], bool(spec.get("core"))
        self.flags = []
        for case, modes in used:
            for flag in case.flags(modes):
                item = "%s: %s" % (case.name, flag)
                if item not in self.flags:
                    self.flags.append(item)
        self.other_builds = sorted({(c.name, "ccflutter %s, %s" % (c.software_version, short_commit(c.git_commit)))
                                    for c, _ in used if c.git_commit != c.study.commit
                                    or c.software_version != c.study.version})

    def threshold(self):
        unit = self.metric.unit if self.metric else None
        return expectation_text(self.spec["expect"], unit)

    def to_json(self):
        return {"name": self.name, "core": self.core, "status": self.status,
                "value": None if self.metric is None else self.metric.shown(),
                "threshold": self.threshold(), "reason": self.reason, "flags": self.flags}


def run_check(results, spec):
    ctx = Context(results)
    m = spec["metric"]
    try:
        metric = METRICS[m["kind"]](ctx, m)
    except NoData as e:
        return CheckResult(spec, NO_DATA, reason=str(e), used=ctx.used)
    status = PASS if expectation_holds(metric.value, spec["expect"]) else FAIL
    return CheckResult(spec, status, metric, used=ctx.used)


def verdict(checks):
    """The one rule of every claim (claims.yaml): no data if a core check has none; reproduced
    if every check passes; not reproduced if every core check fails; partly otherwise."""
    core = [c for c in checks if c.core]
    if not core or any(c.status == NO_DATA for c in core):
        return NO_DATA
    if all(c.status == PASS for c in checks):
        return REPRODUCED
    if all(c.status == FAIL for c in core):
        return NOT_REPRODUCED
    return PARTLY


class Unflagged:
    """A check with flagged inputs, counted as no data for the verdict without flagged data."""

    def __init__(self, check):
        self.core, self.status = check.core, NO_DATA if check.flags else check.status


class ClaimResult:
    def __init__(self, claim, checks, diagnostics):
        self.claim, self.checks = claim, checks
        self.evidence, self.reasons, self.notes = diagnostics
        self.verdict = verdict(checks)
        flagged = [c for c in checks if c.flags]
        self.verdict_without_flagged = verdict([Unflagged(c) for c in checks]) if flagged else self.verdict
        self.kind = "calibrated" if claim.get("calibrated") else "predicted"
        if self.verdict not in (REPRODUCED, NO_DATA) and not self.reasons:
            failed = [c.name for c in checks if c.status != PASS]
            self.reasons = ["not explained by a computed diagnostic; the check(s) that do not hold: %s"
                            % "; ".join(failed)]

    def to_json(self):
        return {"id": self.claim["id"], "kind": self.kind, "verdict": self.verdict,
                "verdict_without_flagged": self.verdict_without_flagged,
                "checks": [c.to_json() for c in self.checks], "evidence": self.evidence,
                "reasons": self.reasons, "notes": self.notes}


# ---- diagnostics: computed evidence that a reason may rest on --------------------------------

def check_named(checks, name):
    for c in checks:
        if c.name == name:
            return c
    return None


def d_r2_frequency_change(results, claim, checks):
    ev, reasons, notes = [], [], []
    ctx = Context(results)
    c = ctx.case({"study": "fig06_cantilever_high_blowing", "case": "unblown_pitch_rate"}, ["1B"])
    r = ctx.case({"study": "fig05_cantilever_no_blowing"}, ["1B"])
    v, ch = frequency_changes(c, r, "1B")
    k = int(np.argmax(np.abs(ch)))
    onset = [x for x in c.find("1B", "flutter_onset")]
    recovery = [x for x in c.find("1B", "flutter_recovery")]
    lo = onset[0]["velocity"] if onset else None
    hi = recovery[0]["velocity"] if recovery else c.velocity[-1]
    ev.append("1B frequency change against the unblown wing largest at %s (%+.1f %%); 1B unstable from %s to %s; least damping %s at %s"
              % (fv(v[k]), 100 * ch[k], fv(lo) if lo is not None else "(no onset)", fv(hi), fz(c.least("1B")), fv(c.mode_row("1B")["velocity"])))
    freq = check_named(checks, "1B and 1T frequencies not significantly changed")
    if freq is not None and freq.status == FAIL and lo is not None:
        if lo <= v[k] <= hi:
            reasons.append("the largest 1B frequency change (%+.1f %% at %s) lies inside its unstable range (%s to %s), "
                           "where its least damping is %s: the frequency shift comes with the CC flutter itself"
                           % (100 * ch[k], fv(v[k]), fv(lo), fv(hi), fz(c.least("1B"))))
        else:
            reasons.append("the largest 1B frequency change (%+.1f %% at %s) lies outside its unstable range (%s to %s): "
                           "it is not explained by the CC flutter" % (100 * ch[k], fv(v[k]), fv(lo), fv(hi)))
    return ev, reasons, notes


def d_r2_pitch_rate_reading(results, claim, checks):
    ev, reasons, notes = [], [], []
    ctx = Context(results)
    lit = ctx.case({"study": "fig06_cantilever_high_blowing", "case": "table_pitch_rate"}, ["1T"])
    ev.append("with aero.pitch_rate_moment: table (Eq. 3b literally): 1T %s; least damping %s"
              % (crossing_list(lit, "1T"), fz(lit.least("1T"))))
    unaffected = check_named(checks, "1T unaffected by blowing")
    if unaffected is not None and unaffected.status == PASS and lit.least("1T") < 0:
        notes.append("1T is unaffected with the unblown slope in the pitch-rate couple (the default, docs/MODEL.md §3); "
                     "with the paper's Eq. 3b taken literally the negative CC slope makes 1T unstable (least damping %s), "
                     "which contradicts the paper's 'The torsion mode is not affected'" % fz(lit.least("1T")))
    return ev, reasons, notes


def d_r3_sensitivity(results, claim, checks):
    ev, reasons, notes = [], [], []
    bff = check_named(checks, "SP stable up to about 800 ft/s, then body-freedom flutter")
    spec = bff.spec
    limit = spec["metric"]["frequency_limit"]
    ctx = Context(results)
    base = ctx.case({"study": "fig07_aircraft_no_blowing"}, ["SP", "1B"])
    w1b = base.natural[base.column("1B")]
    w_sp = abs(base.frequency[-1, base.column("SP")])
    ev.append("fig07: SP frequency at %s is %.2f x the 1B natural frequency (%.2f of %.2f rad/s); SP least damping %s"
              % (fv(base.velocity[-1]), w_sp / w1b, w_sp, w1b, fz(base.least("SP"))))
    try:
        sens = results.study("r03_bff_sensitivity")
    except NoData as e:
        ev.append("no sensitivity study: %s" % e)
        sens = None
    holds, rows, other_ratios = [], [], []
    if sens is not None:
        for cid, c in sens.cases.items():
            if not c.ok():
                rows.append("%s failed (%s)" % (cid, c.message))
                continue
            on = bff_onsets(c, limit)
            w = c.natural[c.column("1B")]
            others = [x for x in c.crossings if x["kind"] == "flutter_onset" and not x["at_start"]
                      and x not in on and x["mode"] != "1T"]
            other_ratios += [abs(x["frequency"]) / w for x in others]
            row = "%s: %s" % (cid, "BFF %s" % fv(on[0]["velocity"]) if on else "no BFF")
            if others:
                row += " (%s flutter at %s, %.2f x 1B)" % (others[0]["mode"], fv(others[0]["velocity"]), abs(others[0]["frequency"]) / w)
            rows.append(row + ", SP least damping %s" % fz(c.least("SP")))
            if on and expectation_holds(on[0]["velocity"], spec["expect"]):
                holds.append(cid)
        ev.append("sensitivity r03_bff_sensitivity (%d cases: 1B frequency and the two wing-mass readings): %s"
                  % (len(sens.cases), "; ".join(rows)))
    if bff.status == FAIL:
        if base.least("SP") > 0:
            reasons.append("the short period stays damped up to %s (least damping %s) while its frequency rises to %.2f x the 1B natural frequency"
                           % (fv(base.velocity[-1]), fz(base.least("SP")), w_sp / w1b))
        if sens is not None:
            reasons.append("body-freedom flutter within %s occurs in %d of %d sensitivity cases%s"
                           % (expectation_text(spec["expect"], "velocity"), len(holds), len(sens.cases),
                              (": " + ", ".join(holds)) if holds else ", so the assumed stiffness and wing mass do not explain its absence"))
        if other_ratios:
            reasons.append("the other flutter onsets of the sensitivity cases are at %.2f-%.2f x the 1B natural frequency, above the BFF limit of %.2f x"
                           % (min(other_ratios), max(other_ratios), limit))
    return ev, reasons, notes


def sweep_of(c):
    try:
        cfg = yaml.safe_load(c.config_yaml) or {}
        return float(cfg.get("wing", {}).get("sweep", 0.0)), cfg.get("wing", {}).get("blowing", {}) or {}
    except (yaml.YAMLError, AttributeError, TypeError, ValueError):
        raise NoData("%s: config_yaml unreadable" % c.name)


def ordering(req):
    """'+45 deg 0.3961 > -45 deg 0.3055 > 0 deg 0.2894' (most unstable first)."""
    return " > ".join("%+d deg %s" % (k, fz(v)) for k, v in sorted(req.items(), key=lambda kv: -kv[1]))


def d_r5_blowing_schedule(results, claim, checks):
    ev, reasons, notes = [], [], []
    ctx = Context(results)
    fig09 = {s: ctx.case({"study": "fig09_cantilever_sweep", "case": "sweep=%d" % s}, ["1B"]) for s in (-45, 0, 45)}
    ev.append("constant pressure ratio (fig09): %s" % ordering({s: c.required("1B") for s, c in fig09.items()}))
    # C_mu at the first airspeed of each case: C_mu M^2 / M_n^2, M_n = M cos(sweep), M from the file
    cmu = {}
    for s, c in fig09.items():
        sweep, blowing = sweep_of(c)
        if blowing.get("schedule") == "constant_pressure_ratio" and c.mach.size:
            mn = c.mach[0] * math.cos(math.radians(sweep))
            cmu[s] = float(blowing["cmu_mach2"]) / mn ** 2
    if cmu:
        ev.append("C_mu at the first airspeed (%s): %s" % (fv(fig09[0].velocity[0]), ", ".join("%+d deg %.3f" % kv for kv in sorted(cmu.items()))))
    aft_weakest = check_named(checks, "aft-swept weaker than the straight wing")
    fwd = check_named(checks, "aft-swept weaker than the forward-swept wing")
    reproduced = all(c.status == PASS for c in (aft_weakest, fwd))
    try:
        cc = {s: ctx.case({"study": "r05_sweep_sensitivity", "case": "constant_cmu_sweep=%d" % s}, ["1B"]) for s in (-45, 0, 45)}
    except NoData as e:
        ev.append("constant C_mu: no data (%s)" % e)
        if not reproduced:
            reasons.append("the constant-C_mu study (r05_sweep_sensitivity) is not available, so the blowing schedule is not tested as a cause")
        return ev, reasons, notes
    creq = {s: c.required("1B") for s, c in cc.items()}
    _, cblow = sweep_of(cc[0])
    ev.append("constant C_mu = %s (r05_sweep_sensitivity): %s" % (cblow.get("cmu", "?"), ordering(creq)))
    cmu_weakest = creq[45] < min(creq[0], creq[-45])
    if not reproduced:
        if cmu_weakest:
            reasons.append("at constant C_mu the aft-swept wing is the weakest, as the paper finds: the reversal comes with the "
                           "constant-pressure-ratio schedule, whose C_mu = C_mu M^2 / M_n^2 grows as the normal Mach number falls with sweep%s"
                           % ((" (%s at the first airspeed)" % ", ".join("%+d deg %.3f" % kv for kv in sorted(cmu.items()))) if cmu else ""))
        else:
            reasons.append("at constant C_mu the aft-swept wing is not the weakest either (%s), so the blowing schedule does not explain "
                           "the difference from the paper (no computed diagnostic here separates the other inputs, such as the assumed "
                           "airfoil table)" % ordering(creq))
    return ev, reasons, notes


def d_r10_each_change(results, claim, checks):
    ev, reasons, notes = [], [], []
    ctx = Context(results)
    st = "fig12_tail"
    for sweep in (45, -45):
        req = {lab: ctx.case({"study": st, "case": "%s_sweep=%d" % (lab, sweep)}, ["1B"]).required("1B")
               for lab in ("no_tail_cg", "tail_cg", "no_tail_aft", "tail_aft")}
        base = req["no_tail_cg"]
        ev.append("%+d deg, required 1B damping: at the CG without tail %s; tail only %s; aft position only %s; both %s"
                  % (sweep, fz(base), *("%s (%+.0f %%)" % (fz(req[k]), 100 * (req[k] / base - 1)) if base else fz(req[k])
                                        for k in ("tail_cg", "no_tail_aft", "tail_aft"))))
    a = ctx.case({"study": st, "case": "no_tail_cg_sweep=45"}, ["SP"])
    b = ctx.case({"study": st, "case": "tail_aft_sweep=45"}, ["SP"])
    ra, rb = a.find("SP", "divergence_recovery"), b.find("SP", "divergence_recovery")
    ev.append("+45 deg SP: at the CG without tail %s; with tail and aft wing %s" % (crossing_list(a, "SP"), crossing_list(b, "SP")))
    if ra and rb and rb[0]["velocity"] < ra[0]["velocity"]:
        notes.append("consistent with the paper's explanation (the changes stabilise the short period of the aft-swept aircraft): "
                     "its static instability ends at %s with tail and aft wing against %s without"
                     % (fv(rb[0]["velocity"]), fv(ra[0]["velocity"])))
    return ev, reasons, notes


DIAGNOSTICS = {
    "r2_frequency_change": d_r2_frequency_change,
    "r2_pitch_rate_reading": d_r2_pitch_rate_reading,
    "r3_sensitivity": d_r3_sensitivity,
    "r5_blowing_schedule": d_r5_blowing_schedule,
    "r10_each_change": d_r10_each_change,
}


def run_diagnostics(results, claim, checks):
    ev, reasons, notes = [], [], []
    for name in claim.get("diagnostics", []):
        try:
            e, r, n = DIAGNOSTICS[name](results, claim, checks)
        except NoData as x:
            e, r, n = ["%s: no data (%s)" % (name, x)], [], []
        ev += e
        reasons += r
        notes += n
    return ev, reasons, notes


def evaluate(results, claims):
    out = []
    for claim in claims:
        checks = [run_check(results, spec) for spec in claim["checks"]]
        out.append(ClaimResult(claim, checks, run_diagnostics(results, claim, checks)))
    return out


# ---- the claims file -------------------------------------------------------------------------

class ClaimsError(Exception):
    pass


def load_claims(path):
    try:
        with open(path) as f:
            doc = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        raise ClaimsError("%s: %s" % (path, e))
    claims = doc.get("claims") if isinstance(doc, dict) else None
    if not isinstance(claims, list) or not claims:
        raise ClaimsError("%s: no list 'claims'" % path)
    problems = []
    for i, c in enumerate(claims):
        where = "%s: claims[%d] %s" % (path, i, c.get("id", "?") if isinstance(c, dict) else "")
        if not isinstance(c, dict):
            problems.append(where + ": not a map")
            continue
        for key in ("id", "figure", "title", "paper", "checks"):
            if key not in c:
                problems.append("%s: missing '%s'" % (where, key))
        checks = c.get("checks") or []
        if len(checks) < 2:
            problems.append("%s: needs at least two checks, so that every verdict is reachable" % where)
        if not any(k.get("core") for k in checks):
            problems.append("%s: no core check" % where)
        for k in checks:
            kind = (k.get("metric") or {}).get("kind")
            if kind not in METRICS:
                problems.append("%s: check '%s': unknown metric kind '%s'" % (where, k.get("name"), kind))
            e = k.get("expect")
            if not (isinstance(e, dict) and len(e) == 1 and next(iter(e)) in
                    ("between", "below", "at_most", "above", "at_least", "equals")):
                problems.append("%s: check '%s': expect must be one of between/below/at_most/above/at_least/equals" % (where, k.get("name")))
            if not (k.get("source") or {}).get("quote"):
                problems.append("%s: check '%s': no quoted source" % (where, k.get("name")))
        for d in c.get("diagnostics", []):
            if d not in DIAGNOSTICS:
                problems.append("%s: unknown diagnostic '%s'" % (where, d))
    if problems:
        raise ClaimsError("\n".join(problems))
    return claims


# ---- the report ------------------------------------------------------------------------------

def plot_links(plots_dir, report_dir, studies):
    if not plots_dir or not os.path.isdir(plots_dir):
        return ""
    names = sorted(os.listdir(plots_dir))
    links = []
    for study in studies:
        for n in names:
            if n.startswith(study + "_") and n.endswith(".png") and not n.endswith("_locus.png"):
                rel = os.path.relpath(os.path.join(plots_dir, n), report_dir)
                links.append("[%s](%s)" % (n[:-4], rel))
    return " ".join(links)


def cell(s):
    return str(s).replace("|", "/").replace("\n", " ")


def source_text(src):
    out = "\"%s\"" % src["quote"]
    if src.get("assumed"):
        out += "; assumed: %s" % src["assumed"]
    return out


def counts_row(results, kind):
    n = {v: 0 for v in VERDICTS}
    for r in results:
        if r.kind == kind:
            n[r.verdict] += 1
    return n


def grouped(pairs, most=3):
    """(case name, build) pairs as 'build: n case(s) (a, b, c and 2 more)' per build."""
    by_build = {}
    for name, build in sorted(pairs):
        by_build.setdefault(build, []).append(name)
    out = []
    for build, names in sorted(by_build.items()):
        shown = ", ".join(names[:most]) + (" and %d more" % (len(names) - most) if len(names) > most else "")
        out.append("%s: %d case(s) (%s)" % (build, len(names), shown))
    return out


def claim_section(r, plots, report_dir):
    c = r.claim
    lines = ["### %s (%s): %s: **%s**" % (c["id"], c["figure"], c["title"], r.verdict), "",
             "The paper: \"%s\"" % " ".join(c["paper"].split()), ""]
    if c.get("calibrated"):
        lines += ["Calibrated: %s." % " ".join(c["calibrated"].split()), ""]
    lines += ["| check | core | computed | threshold | source | result |", "|---|---|---|---|---|---|"]
    for k in r.checks:
        computed = k.metric.shown() if k.metric else "no data"
        evidence = k.metric.evidence if k.metric else k.reason
        result = k.status + (" (flagged data)" if k.flags else "")
        lines.append("| %s | %s | **%s**: %s | %s | %s | %s |" % (
            cell(k.name), "yes" if k.core else "", cell(computed), cell(evidence), cell(k.threshold()),
            cell(source_text(k.spec["source"])), result))
    lines.append("")
    if r.evidence:
        lines += ["Diagnostics:", ""] + ["- " + e for e in r.evidence] + [""]
    if r.reasons:
        lines += ["Why: " + "; ".join(r.reasons) + ".", ""]
    for n in r.notes:
        lines += ["Note: " + n + ".", ""]
    flags = [f for k in r.checks for f in k.flags]
    if flags:
        effect = ("the verdict does not depend on them" if r.verdict_without_flagged == r.verdict else
                  "without the checks that use them the verdict would be **%s**" % r.verdict_without_flagged)
        lines += ["Flagged data used (%s):" % effect, ""] + ["- " + f for f in dict.fromkeys(flags)] + [""]
    builds = grouped({b for k in r.checks for b in k.other_builds})
    if builds:
        lines += ["Computed by another build than their file's (from the cache): " + "; ".join(builds) + ".", ""]
    links = plot_links(plots, report_dir, c.get("studies", []))
    if links:
        lines += ["Plots: " + links, ""]
    return lines


def report_text(results, evaluated, claims_path, plots, report_dir):
    lines = ["# ccflutter: reproduction of Haas & Chopra, claims R1-R11", "",
             "Generated by `scripts/make_report.py` from the HDF5 files in `%s/` alone (`make paper`); "
             "the claims, their checks and thresholds are `%s` (docs/PAPER_RESULTS.md explains them). "
             "A claim is *calibrated* when an assumed input was chosen so that it holds, *predicted* otherwise; "
             "the two are counted apart. Verdict rule: **no data** if a core check cannot be computed, "
             "**reproduced** if every check passes, **not reproduced** if every core check fails, **partly** otherwise."
             % (results.folder, os.path.relpath(claims_path)), ""]
    # what the computations used, from the files
    prm = {}
    for st in results.studies.values():
        for c in st.cases.values():
            try:
                cfg = yaml.safe_load(c.config_yaml) or {}
                key = str((cfg.get("aero") or {}).get("pitch_rate_moment", "unblown"))
            except yaml.YAMLError:
                key = "unreadable config"
            prm[key] = prm.get(key, 0) + 1
    if prm:
        lines += ["Required structural damping is max(0, -min zeta) of a mode over the airspeeds where it is oscillatory. "
                  "The circulatory pitch-rate couple (aero.pitch_rate_moment, docs/MODEL.md §3) in the result files: %s."
                  % ", ".join("%s in %d case(s)" % kv for kv in sorted(prm.items())), ""]
    lines += ["## Summary", "", "| claims | reproduced | partly | not reproduced | no data |", "|---|---|---|---|---|"]
    for kind in ("predicted", "calibrated"):
        n = counts_row(evaluated, kind)
        total = sum(n.values())
        lines.append("| %s (%d) | %s |" % (kind, total, " | ".join(str(n[v]) for v in VERDICTS)))
    lines += ["", "| claim | figure | kind | verdict | checks passed | flagged data |", "|---|---|---|---|---|---|"]
    for r in evaluated:
        passed = sum(1 for k in r.checks if k.status == PASS)
        flagged = "yes (verdict without it: %s)" % r.verdict_without_flagged if any(k.flags for k in r.checks) else ""
        lines.append("| %s | %s | %s | **%s** | %d of %d | %s |" % (
            r.claim["id"], r.claim["figure"], r.kind, r.verdict, passed, len(r.checks), flagged))
    lines.append("")
    for kind, title in (("predicted", "Predicted claims"), ("calibrated", "Calibrated claims")):
        group = [r for r in evaluated if r.kind == kind]
        lines += ["## %s" % title, ""]
        if not group:
            lines += ["None.", ""]
        for r in group:
            lines += claim_section(r, plots, report_dir)
    lines += provenance_section(results)
    return "\n".join(lines) + "\n"


def provenance_section(results):
    lines = ["## Result files", "", "| study | cases | failed | complete | ccflutter | commit | created |", "|---|---|---|---|---|---|---|"]
    for name, st in sorted(results.studies.items()):
        failed = sum(1 for c in st.cases.values() if not c.ok())
        lines.append("| %s | %d | %d | %s | %s | %s | %s |" % (name, len(st.cases), failed, "yes" if st.complete else "**no**",
                                                            st.version, short_commit(st.commit), st.created))
    lines.append("")
    for name, err in sorted(results.errors.items()):
        lines.append("- unreadable: %s" % err)
    failed = ["%s: %s" % (c.name, c.message) for st in results.studies.values() for c in st.cases.values() if not c.ok()]
    if failed:
        lines += ["Failed cases (the checks that need them have no data):", ""] + ["- " + f for f in failed] + [""]
    other = {}
    for name, st in sorted(results.studies.items()):
        for c in st.cases.values():
            if c.git_commit != st.commit or c.software_version != st.version:
                build = "ccflutter %s, commit %s" % (c.software_version, c.git_commit)
                other.setdefault(build, {}).setdefault(name, 0)
                other[build][name] += 1
    if other:
        lines += ["Cases computed by another build than their file's (read from the cache; same numerics, "
                  "since the case key holds the numerics hash):", ""]
        for build, studies in sorted(other.items()):
            lines.append("- %s: %d case(s): %s" % (build, sum(studies.values()),
                                                    ", ".join("%s (%d)" % kv for kv in studies.items())))
        lines.append("")
    flagged = ["%s: %s" % (c.name, "; ".join(c.flags(c.labels)))
               for st in results.studies.values() for c in st.cases.values() if c.ok() and c.flags(c.labels)]
    lines += ["Cases with flagged tracking, notes or solver fallbacks (tracking_flagged, notes, solver_eigen_steps): %s" % ("none" if not flagged else ""), ""]
    lines += ["- " + f for f in flagged] + ([""] if flagged else [])
    return lines


def write_atomic(path, content):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    tmp = "%s.tmp.%d" % (path, os.getpid())
    with open(tmp, "w") as out:
        out.write(content)
    os.replace(tmp, path)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--results", default="results", help="folder with the <study>.h5 files")
    p.add_argument("--plots", default="results/plots", help="folder with the PNG plots")
    p.add_argument("--claims", default=os.path.join(HERE, "claims.yaml"), help="the claims file")
    p.add_argument("-o", "--output", default="results/REPORT.md")
    p.add_argument("--json", help="also write the verdicts and check values as JSON here")
    a = p.parse_args(argv)
    try:
        claims = load_claims(a.claims)
    except ClaimsError as e:
        print("make_report: %s" % e, file=sys.stderr)
        return 2
    results = Results(a.results)
    for err in results.errors.values():
        print("make_report: unreadable result file %s" % err, file=sys.stderr)
    evaluated = evaluate(results, claims)
    report_dir = os.path.dirname(os.path.abspath(a.output))
    write_atomic(a.output, report_text(results, evaluated, a.claims, a.plots, report_dir))
    summary = {kind: counts_row(evaluated, kind) for kind in ("predicted", "calibrated")}
    if a.json:
        write_atomic(a.json, json.dumps({"claims": [r.to_json() for r in evaluated], "counts": summary}, indent=1) + "\n")
    print("make_report: %s (%s)" % (a.output, "; ".join(
        "%s: %s" % (kind, ", ".join("%d %s" % (n, v) for v, n in summary[kind].items() if n)) for kind in summary)))
    return 0


if __name__ == "__main__":
    sys.exit(main())

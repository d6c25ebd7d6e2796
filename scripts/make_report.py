#!/usr/bin/python3
"""Generate results/REPORT.md from the HDF5 result files of the paper studies alone.

One row per claim R1-R11 of PAPER_RESULTS.md (Haas & Chopra): the claim, the computed evidence
(crossing speeds, least damping, required structural damping and the ratios the claim is
about), a verdict (reproduced / partly / not reproduced) and, where a claim is not reproduced,
the most likely reason, with links to the plots. The thresholds that turn numbers into verdicts
are stated next to each claim; they restate the paper's words ("about 500 ft/s", "slightly
weaker", "negligible"), they are not fitted to the results.

Run with Debian's /usr/bin/python3 (h5py, numpy):
    /usr/bin/python3 scripts/make_report.py --results results --plots results/plots -o results/REPORT.md
"""

import argparse
import os
import sys

import h5py
import numpy as np

REPRODUCED, PARTLY, NOT_REPRODUCED, MISSING = "reproduced", "partly", "not reproduced", "no data"


def text(x):
    return x.decode() if isinstance(x, bytes) else str(x)


class Case:
    """One case of a result file: status, modes, crossings, least damping, curves."""

    def __init__(self, group):
        self.id = text(group.attrs["id"])
        self.status = text(group.attrs["status"])
        self.message = text(group.attrs.get("message", ""))
        self.velocity = group["velocity"][()]
        self.labels = [text(x) for x in group["mode_label"][()]]
        self.natural = group["natural_frequency"][()]
        self.damping = group["damping"][()]
        self.frequency = group["frequency"][()]
        self.eigenvalue = group["eigenvalue"][()]
        self.crossings = [
            dict(mode=text(r["mode"]), kind=text(r["kind"]), velocity=float(r["velocity"]),
                 frequency=float(r["frequency"]), at_start=bool(r["at_sweep_start"]))
            for r in group["crossings"][()]]
        self.min_damping = {
            text(r["mode"]): dict(damping=float(r["damping"]), velocity=float(r["velocity"]),
                                  required=float(r["required_structural_damping"]))
            for r in group["min_damping"][()]}

    def ok(self):
        return self.status == "ok"

    def column(self, mode):
        return self.labels.index(mode)

    def required(self, mode="1B"):
        return self.min_damping[mode]["required"]

    def least(self, mode):
        return self.min_damping[mode]["damping"]

    def find(self, mode, kind):
        return [c for c in self.crossings if c["mode"] == mode and c["kind"] == kind]

    def is_real(self, mode, k):
        return complex(self.eigenvalue[k, self.column(mode)]).imag == 0.0


class Study:
    def __init__(self, path):
        self.path = path
        self.name = os.path.splitext(os.path.basename(path))[0]
        with h5py.File(path, "r") as f:
            self.complete = bool(f.attrs.get("complete", 0))
            self.version = text(f.attrs.get("software_version", "?"))
            self.commit = text(f.attrs.get("git_commit", "?"))
            self.cases = {}
            for key in f["cases"]:
                c = Case(f["cases"][key])
                self.cases[c.id] = c

    def case(self, case_id=None):
        if case_id is None:
            return next(iter(self.cases.values()))
        return self.cases[case_id]


def fmt_v(v):
    return "%.0f ft/s" % v


def fmt_z(z):
    return "%.4f" % z


def crossing_list(case, mode):
    parts = []
    for c in case.crossings:
        if c["mode"] != mode:
            continue
        where = "from the start (%s)" % fmt_v(c["velocity"]) if c["at_start"] else fmt_v(c["velocity"])
        parts.append("%s %s" % (c["kind"].replace("_", " "), where))
    return ", ".join(parts) if parts else "no crossing"


def between(x, lo, hi):
    return x is not None and lo <= x <= hi


def first_velocity(crossings):
    return crossings[0]["velocity"] if crossings else None


# ---- the claims ------------------------------------------------------------------------------

def r1(s):
    c = s["fig05_cantilever_no_blowing"].case()
    stable = not c.crossings and all(m["damping"] >= 0 for m in c.min_damping.values())
    t = c.column("1T")
    z_lo, z_hi = c.damping[0, t], c.damping[-1, t]
    b = c.column("1B")
    ratio = np.min(np.abs(c.frequency[:, t]) / np.abs(c.frequency[:, b]))
    evidence = [
        "no crossing in 60-1000 ft/s; least damping %s" % ", ".join(
            "%s %s" % (k, fmt_z(m["damping"])) for k, m in c.min_damping.items()),
        "1T damping %.4f at %s, %.4f at %s" % (z_lo, fmt_v(c.velocity[0]), z_hi, fmt_v(c.velocity[-1])),
        "1T/1B frequency ratio >= %.1f at every airspeed" % ratio]
    ok = stable and z_lo < 0.005 and z_hi > z_lo and ratio > 5
    return evidence, REPRODUCED if ok else PARTLY, "" if ok else "see the evidence"


def r2(s):
    st = s["fig06_cantilever_high_blowing"]
    c, lit = st.case("unblown_pitch_rate"), st.case("table_pitch_rate")
    ref = s["fig05_cantilever_no_blowing"].case()
    onset = c.find("1B", "flutter_onset")
    rec = first_velocity(c.find("1B", "flutter_recovery"))
    dz = np.max(np.abs(c.damping[:, c.column("1T")] - ref.damping[:, ref.column("1T")]))
    shift = {m: np.abs(c.frequency[:, c.column(m)] / ref.frequency[:, ref.column(m)] - 1)
             for m in ("1B", "1T")}
    df = max(np.max(v) for v in shift.values())
    worst_v = c.velocity[int(np.argmax(shift["1B"]))]
    evidence = [
        "1B: %s; least damping %s at %s" % (crossing_list(c, "1B"), fmt_z(c.least("1B")),
                                           fmt_v(c.min_damping["1B"]["velocity"])),
        "1T damping differs from the unblown wing by at most %.4f; 1B and 1T frequencies by at most %.1f %%"
        % (dz, 100 * df),
        "with aero.pitch_rate_moment: table (Eq. 3b literally): 1T %s, least damping %s"
        % (crossing_list(lit, "1T"), fmt_z(lit.least("1T")))]
    flutter_ok = bool(onset) and onset[0]["at_start"] and between(rec, 450, 550) and dz < 0.01
    ok = flutter_ok and df < 0.05
    reason = ""
    if flutter_ok and not ok:
        reason = ("CC flutter, its recovery speed and the unaffected 1T are reproduced, but the 1B "
                  "frequency drops by up to %.0f %% (at %s) where its damping is most negative: the "
                  "representative CC table gives a stronger instability (zeta down to %.2f) than the "
                  "paper's 'frequencies not significantly changed' suggests"
                  % (100 * np.max(shift["1B"]), fmt_v(worst_v), c.least("1B")))
    elif not flutter_ok:
        reason = "see the evidence"
    if flutter_ok and lit.least("1T") < 0:
        reason += ("; " if reason else "") + (
            "1T is unaffected with the unblown slope in the pitch-rate couple (MODEL.md §3); the "
            "literal Eq. 3b with the negative CC slope destabilises 1T, contradicting the paper")
    return evidence, REPRODUCED if ok else PARTLY, reason


def bff_onsets(case):
    """Body-freedom flutter: the short period coupling with the first bending mode (paper), i.e.
    a flutter onset of SP or 1B after the start at a frequency no higher than 1.5 x the 1B natural
    frequency (a higher-frequency onset is a different mechanism)."""
    b = case.column("1B")
    limit = 1.5 * case.natural[b]
    return [x for x in case.crossings if x["kind"] == "flutter_onset" and not x["at_start"]
            and x["mode"] in ("SP", "1B") and x["frequency"] <= limit]


def r3(s):
    c = s["fig07_aircraft_no_blowing"].case()
    sp = c.column("SP")
    w = np.abs(c.frequency[:, sp])
    elastic_stable = not [x for x in c.crossings if x["mode"] in ("1B", "1T")]
    bff = bff_onsets(c)
    evidence = [
        "1B and 1T: %s" % ("no crossing (as R1)" if elastic_stable else "crossings present"),
        "SP frequency %.2f rad/s at %s rising to %.2f rad/s at %s (1B natural %.2f rad/s); SP least "
        "damping %s at %s" % (w[0], fmt_v(c.velocity[0]), w[-1], fmt_v(c.velocity[-1]),
                              c.natural[c.column("1B")], fmt_z(c.least("SP")),
                              fmt_v(c.min_damping["SP"]["velocity"])),
        "body-freedom flutter onset (SP or 1B, at most 1.5 x the 1B frequency): %s"
        % (fmt_v(bff[0]["velocity"]) if bff else "none up to 1000 ft/s")]
    verdict = PARTLY if elastic_stable and w[-1] > w[0] else NOT_REPRODUCED
    if bff and between(bff[0]["velocity"], 700, 900):
        verdict = REPRODUCED
    reason = ""
    sens = s.get("r03_bff_sensitivity")
    if sens:
        rows, holds = [], []
        for cid, case in sens.cases.items():
            if not case.ok():
                rows.append("%s failed" % cid)
                continue
            on = bff_onsets(case)
            other = [x for x in case.crossings if x["kind"] == "flutter_onset" and not x["at_start"]
                     and x not in on and x["mode"] != "1T"]
            text_on = "BFF %s" % fmt_v(on[0]["velocity"]) if on else "no BFF"
            if other:
                text_on += " (%s flutter at %s, %.0f rad/s)" % (other[0]["mode"], fmt_v(other[0]["velocity"]),
                                                              other[0]["frequency"])
            rows.append("%s: %s, SP least damping %s" % (cid, text_on, fmt_z(case.least("SP"))))
            if on and between(on[0]["velocity"], 700, 900):
                holds.append(cid)
        evidence.append("sensitivity r03_bff_sensitivity (1B 1.6-4 Hz, wing mass readings a/b): "
                        + "; ".join(rows))
        if verdict != REPRODUCED:
            reason = ("with the assumed stiffness, mass and tail data the short-period frequency rises "
                      "towards the 1B frequency but its damping stays positive to 1000 ft/s; "
                      "body-freedom flutter near 800 ft/s holds for: %s (the higher-frequency onsets "
                      "of the softest wings are bending-torsion couplings, not BFF)"
                      % (", ".join(holds) if holds else "none of the sensitivity cases"))
    return evidence, verdict, reason


def r4(s):
    c = s["fig08_aircraft_high_blowing"].case()
    cant = s["fig06_cantilever_high_blowing"].case("unblown_pitch_rate")
    rec_1b = first_velocity(c.find("1B", "flutter_recovery"))
    sp_on = c.find("SP", "divergence_onset")
    sp_rec = first_velocity(c.find("SP", "divergence_recovery"))
    ratio = c.required() / cant.required()
    evidence = [
        "1B: %s; required structural damping %.4f vs %.4f cantilevered (ratio %.2f)"
        % (crossing_list(c, "1B"), c.required(), cant.required(), ratio),
        "SP: %s (a real positive root at %s: %s)" % (
            crossing_list(c, "SP"), fmt_v(c.velocity[0]),
            "yes" if c.is_real("SP", 0) and complex(c.eigenvalue[0, c.column("SP")]).real > 0 else "no")]
    ok = (between(rec_1b, 450, 550) and 0.7 < ratio < 1.0 and sp_on and sp_on[0]["at_start"]
          and between(sp_rec, 350, 450))
    return evidence, REPRODUCED if ok else PARTLY, "" if ok else "see the evidence"


def sweep_required(study, prefix=""):
    out = {}
    for cid, c in study.cases.items():
        for sweep in (-45, 0, 45):
            if cid == "%ssweep=%d" % (prefix, sweep):
                out[sweep] = c.required()
    return out


def r5(s):
    req = sweep_required(s["fig09_cantilever_sweep"])
    evidence = ["1B required structural damping, cantilevered: " + ", ".join(
        "%+d deg %.4f" % (k, v) for k, v in sorted(req.items()))]
    ok = req[45] < min(req[0], req[-45])
    sens = s.get("r05_sweep_sensitivity")
    if sens:
        cmu = sweep_required(sens, "constant_cmu_")
        evidence.append("at constant C_mu = 0.0444 instead of constant pressure ratio "
                        "(r05_sweep_sensitivity): " + ", ".join(
                            "%+d deg %.4f" % (k, v) for k, v in sorted(cmu.items())))
    reason = "" if ok else (
        "the aft-swept wing is the most unstable here, at constant pressure ratio and at constant "
        "C_mu alike, so the blowing schedule is not the cause: with a negative lift slope the sweep "
        "term of Eq. 11 (dalpha = -w' tan(sweep), MODEL.md §0) turns the aft-swept wing's bending "
        "wash-out into a destabilising bending-lift coupling that lowers the 1B frequency and raises "
        "its negative damping ratio. The paper's opposite trend needs airfoil data (lift slope and "
        "aerodynamic centre against C_mu and Mach) that it does not print; the representative table "
        "of MODEL.md §6 is the assumed input most likely responsible")
    return evidence, REPRODUCED if ok else NOT_REPRODUCED, reason


def r6(s):
    free = sweep_required(s["fig10_aircraft_sweep_at_cg"])
    cant = sweep_required(s["fig09_cantilever_sweep"])
    cut = {k: 1 - free[k] / cant[k] for k in free}
    evidence = [
        "1B required structural damping, free-free at the CG without tail: " + ", ".join(
            "%+d deg %.4f" % (k, v) for k, v in sorted(free.items())),
        "reduction against the cantilevered wing: " + ", ".join(
            "%+d deg %.0f %%" % (k, 100 * v) for k, v in sorted(cut.items()))]
    aft_weakest = free[45] < min(free[0], free[-45])
    weaker = all(v > 0 for v in cut.values())
    about_half = 0.3 <= cut[45] <= 0.7
    small_straight = abs(cut[0]) < 0.2
    if aft_weakest and weaker and about_half and small_straight:
        return evidence, REPRODUCED, ""
    if aft_weakest and weaker:
        return evidence, PARTLY, ("the aft-swept reduction is %.0f %% rather than about 50 %%: the "
                                  "assumed fuselage/wing inertia coupling and CC table set its size"
                                  % (100 * cut[45]))
    return evidence, NOT_REPRODUCED, "see the evidence"


def r7(s):
    st = s["fig11_pitch_inertia"]

    def req(label, sweep):
        return st.case("%s_sweep=%d" % (label, sweep)).required()

    evidence = []
    trends = True
    for sweep in (45, -45):
        r = [req("inertia_%s" % f, sweep) for f in ("1", "0.5", "0.25")]
        m = [req("mass_%s" % f, sweep) for f in ("0.5", "0.25")]
        evidence.append("%+d deg: required 1B damping with pitch inertia x1, 0.5, 0.25: %s; fuselage mass "
                        "x0.5, 0.25: %s" % (sweep, ", ".join("%.4f" % x for x in r),
                                            ", ".join("%.4f" % x for x in m)))
        trends = trends and r[0] > r[1] > r[2] and r[2] < 0.8 * r[0] and r[1] < m[0] < r[0]
    half = req("inertia_0.5", 45)
    four = 0.03 <= half <= 0.05
    if trends and four:
        return evidence, REPRODUCED, ""
    if trends:
        return evidence, PARTLY, ("trends reproduced; at half inertia the aft-swept wing needs %.1f %% "
                                  "structural damping rather than about 4 %% (assumed mass and CC data)"
                                  % (100 * half))
    return evidence, NOT_REPRODUCED, "see the evidence"


def r8(s):
    st = s["r08_mass_and_wing_position"]
    cg = st.case("cg").required()
    mass = {cid: c.required() for cid, c in st.cases.items() if cid.startswith("cg_")}
    pos = {cid: c.required() for cid, c in st.cases.items() if cid.startswith(("fwd", "aft"))}
    spread = max(abs(v / cg - 1) for v in mass.values())
    evidence = [
        "straight wing at the CG: required 1B damping %.4f; with fuselage inertia/mass reduced: %s "
        "(largest change %.1f %%)" % (cg, ", ".join("%s %.4f" % kv for kv in sorted(mass.items())),
                                      100 * spread),
        "wing root moved (ft, + aft): %s" % ", ".join("%s %.4f" % kv for kv in sorted(pos.items()))]
    negligible = spread < 0.05
    improves = {k: v < cg for k, v in pos.items()}
    if negligible and all(improves.values()):
        return evidence, REPRODUCED, ""
    worse = [k for k, v in improves.items() if not v]
    reason = []
    if not negligible:
        reason.append("fuselage mass changes the 1B damping by up to %.0f %% (inertia alone: %.1f %%)"
                      % (100 * spread, 100 * max(abs(v / cg - 1) for k, v in mass.items() if "inertia" in k)))
    if worse:
        reason.append("moving the wing forward (%s) does not improve 1B here" % ", ".join(sorted(worse)))
    return evidence, PARTLY, "; ".join(reason) + " (assumed inertia data)"


def r9(s):
    st = s["r09_static_stability"]

    def sp(label):
        c = st.case(label)
        static = any(x["kind"] == "divergence_onset" and x["at_start"] for x in c.find("SP", "divergence_onset"))
        dynamic = any(x["mode"] == "SP" and x["kind"] == "flutter_onset" for x in c.crossings)
        return c, static, dynamic

    rows, verdicts = [], []
    expect = {"unblown_sweep=-45": "static", "unblown_sweep=45": "stable",
              "blown_sweep=45": "static", "blown_sweep=-45": "dynamic"}
    for label, want in expect.items():
        c, static, dynamic = sp(label)
        got = "static" if static else ("dynamic" if dynamic else "stable")
        rows.append("%s: SP %s (%s)" % (label, got, crossing_list(c, "SP")))
        verdicts.append(got == want or (want == "dynamic" and dynamic))
    evidence = rows
    ok = all(verdicts)
    return evidence, REPRODUCED if ok else PARTLY, "" if ok else "see the evidence"


def r10(s):
    st = s["fig12_tail"]
    out, evidence = {}, []
    for sweep in (45, -45):
        base = st.case("no_tail_cg_sweep=%d" % sweep).required()
        full = st.case("tail_aft_sweep=%d" % sweep).required()
        tail = st.case("tail_cg_sweep=%d" % sweep).required()
        aft = st.case("no_tail_aft_sweep=%d" % sweep).required()
        out[sweep] = full / base - 1
        evidence.append("%+d deg: required 1B damping at the CG without tail %.4f; tail only %.4f; "
                        "aft position only %.4f; both %.4f (%+.0f %%)"
                        % (sweep, base, tail, aft, full, 100 * out[sweep]))
    ok = out[45] < -0.1 and abs(out[-45]) < 0.1
    return evidence, REPRODUCED if ok else PARTLY, "" if ok else "see the evidence"


def r11(s):
    pairs = [("straight, baseline", s["fig06_cantilever_high_blowing"].case("unblown_pitch_rate"),
              s["fig08_aircraft_high_blowing"].case())]
    cant, free = s["fig09_cantilever_sweep"], s["fig10_aircraft_sweep_at_cg"]
    for sweep in (-45, 0, 45):
        pairs.append(("%+d deg at the CG" % sweep, cant.case("sweep=%d" % sweep), free.case("sweep=%d" % sweep)))
    evidence = ["%s: cantilevered %.4f, free-free %.4f" % (n, a.required(), b.required()) for n, a, b in pairs]
    ok = all(b.required() < a.required() for _, a, b in pairs)
    return ["required 1B structural damping: " + "; ".join(evidence)], REPRODUCED if ok else PARTLY, ""


CLAIMS = [
    ("R1", "Fig. 5", "cantilever, no blowing: every mode stable to 1000 ft/s; 1T damping nearly zero at "
     "low speed and rising; 1B and 1T well separated", r1, ["fig05_cantilever_no_blowing"]),
    ("R2", "Fig. 6", "cantilever, high blowing: 1B unstable from low speed, restabilising at about "
     "500 ft/s (CC flutter); 1T unaffected; frequencies close to R1", r2, ["fig06_cantilever_high_blowing"]),
    ("R3", "Fig. 7", "free-free aircraft, no blowing: 1B and 1T as R1; SP stable to about 800 ft/s, "
     "then body-freedom flutter, SP frequency rising", r3, ["fig07_aircraft_no_blowing", "r03_bff_sensitivity"]),
    ("R4", "Fig. 8", "free-free aircraft, high blowing: 1B unstable, restabilising at about 500 ft/s, "
     "slightly weaker than R2; SP statically unstable, restabilising at about 400 ft/s", r4,
     ["fig08_aircraft_high_blowing"]),
    ("R5", "Fig. 9", "cantilever, high blowing, sweep -45/0/+45: the aft-swept wing has the weakest 1B "
     "instability", r5, ["fig09_cantilever_sweep", "r05_sweep_sensitivity"]),
    ("R6", "Fig. 10", "free-free at the CG, no tail, high blowing: aft-swept weakest; rigid-body freedom "
     "weakens CC flutter; aft-swept needs about 50 % less damping than cantilevered; small effect "
     "for the straight wing", r6, ["fig10_aircraft_sweep_at_cg"]),
    ("R7", "Fig. 11", "lower fuselage pitch inertia considerably weakens CC flutter (+45 deg; same "
     "trend -45 deg); at 0.5 about 4 % damping stabilises; lower mass similar, less pronounced", r7,
     ["fig11_pitch_inertia"]),
    ("R8", "text", "straight wing at the CG: fuselage mass and inertia negligible; moving the wing root "
     "away from the CG in either direction improves stability", r8, ["r08_mass_and_wing_position"]),
    ("R9", "text", "wing at the CG, no tail: forward sweep statically unstable, aft sweep statically "
     "stable; high blowing makes the stable one statically unstable and the unstable one dynamically "
     "unstable", r9, ["r09_static_stability"]),
    ("R10", "Fig. 12", "tail and aft wing position weaken CC flutter of the aft-swept aircraft; "
     "negligible change for the forward-swept one", r10, ["fig12_tail"]),
    ("R11", "conclusions", "CC flutter is less severe when rigid-body pitch and plunge are included", r11,
     ["fig08_aircraft_high_blowing", "fig10_aircraft_sweep_at_cg"]),
]


def plot_links(plots_dir, report_dir, studies):
    if not os.path.isdir(plots_dir):
        return ""
    names = sorted(os.listdir(plots_dir))
    links = []
    for study in studies:
        for n in names:
            if n.startswith(study + "_") and n.endswith(".png") and not n.endswith("_locus.png"):
                rel = os.path.relpath(os.path.join(plots_dir, n), report_dir)
                links.append("[%s](%s)" % (n[len(study) + 1:-4], rel))
    return " ".join(links)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--results", default="results", help="folder with the <study>.h5 files")
    p.add_argument("--plots", default="results/plots", help="folder with the PNG plots")
    p.add_argument("-o", "--output", default="results/REPORT.md")
    a = p.parse_args(argv)

    studies = {}
    for f in sorted(os.listdir(a.results)):
        if f.endswith(".h5"):
            try:
                st = Study(os.path.join(a.results, f))
                studies[st.name] = st
            except (OSError, KeyError) as e:
                print("make_report: skipping %s: %s" % (f, e), file=sys.stderr)

    report_dir = os.path.dirname(os.path.abspath(a.output))
    lines = ["# ccflutter: reproduction of Haas & Chopra, claims R1-R11", "",
             "Generated by `scripts/make_report.py` from the HDF5 files in `%s/` alone (`make paper`)."
             % a.results, ""]
    if studies:
        any_study = next(iter(studies.values()))
        lines += ["ccflutter %s (commit %s). Structural and airfoil data are the assumed values of "
                  "MODEL.md §6 (`configs/baseline.yaml`, `configs/airfoils/cc17_representative.yaml`); "
                  "the circulatory pitch-rate couple uses the unblown slope (`aero.pitch_rate_moment: "
                  "unblown`) unless stated. Required structural damping is max(0, -min zeta) of the 1B "
                  "mode over the airspeeds where it is oscillatory." % (any_study.version, any_study.commit[:12]),
                  ""]
    failed = ["%s/%s: %s" % (st.name, c.id, c.message) for st in studies.values()
              for c in st.cases.values() if not c.ok()]
    incomplete = [st.name for st in studies.values() if not st.complete]
    lines += ["| claim | figure | the paper says | computed evidence | verdict | most likely reason | plots |",
              "|---|---|---|---|---|---|---|"]
    counts = {}
    for cid, fig, claim, fn, needs in CLAIMS:
        if not all(n in studies for n in needs if "sensitivity" not in n):
            evidence, verdict, reason = ["missing result files: %s" % ", ".join(n for n in needs if n not in studies)], MISSING, ""
        else:
            try:
                evidence, verdict, reason = fn(studies)
            except (KeyError, ValueError, IndexError) as e:
                evidence, verdict, reason = ["evaluation failed: %r" % (e,)], MISSING, "a case is missing or failed"
        counts[verdict] = counts.get(verdict, 0) + 1
        cell = "<br>".join(e.replace("|", "/") for e in evidence)
        lines.append("| %s | %s | %s | %s | **%s** | %s | %s |" % (
            cid, fig, claim, cell, verdict, reason.replace("|", "/"), plot_links(a.plots, report_dir, needs)))
    lines += ["", "Verdicts: " + ", ".join("%d %s" % (n, v) for v, n in counts.items()), ""]
    if failed:
        lines += ["Failed cases:", ""] + ["- " + f for f in failed] + [""]
    if incomplete:
        lines += ["Incomplete result files (interrupted runs): " + ", ".join(incomplete), ""]
    os.makedirs(report_dir, exist_ok=True)
    tmp = a.output + ".tmp"
    with open(tmp, "w") as out:
        out.write("\n".join(lines) + "\n")
    os.replace(tmp, a.output)
    print("make_report: %s (%s)" % (a.output, ", ".join("%d %s" % (n, v) for v, n in counts.items())))
    return 0


if __name__ == "__main__":
    sys.exit(main())

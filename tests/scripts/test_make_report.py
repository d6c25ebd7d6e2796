#!/usr/bin/python3
"""Tests of scripts/make_report.py and scripts/claims.yaml against small synthetic result files.

1. Every verdict of every claim (reproduced, partly, not reproduced, no data) is forced from the
   files alone, including missing files, failed cases and an incomplete file.
2. Boundary scenarios put each numeric threshold's metric just inside and just outside it; the
   expected verdicts are written here, not read from claims.yaml, so changing a threshold fails
   them. The last test proves it for every numeric threshold: each one moved by 5 % changes at
   least one expected verdict.
3. Reasons follow their diagnostics (R5: the constant-C_mu ordering), flagged tracking, notes,
   failed cases and other builds' cases are named with their effect, the report's reader agrees
   with `ccflutter summary --json` on real files of the C++ writer.

Usage: test_make_report.py [CCFLUTTER REAL_RESULT.h5]   (exit 0 when every test passes)
"""

import copy
import json
import os
import pickle
import shutil
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "scripts"))
sys.path.insert(0, HERE)

import make_report as mr  # noqa: E402
import synthetic_results as syn  # noqa: E402

CLAIMS_PATH = os.environ.get("CLAIMS", os.path.join(HERE, "..", "..", "scripts", "claims.yaml"))
R, P, N, D = mr.REPRODUCED, mr.PARTLY, mr.NOT_REPRODUCED, mr.NO_DATA

failures = []


def expect(cond, what):
    if not cond:
        failures.append(what)
    return cond


# ---- scenarios: (name, claim, expected verdict, mutation of the nominal studies) ------------

def req(study, cid, value, mode="1B"):
    def f(S):
        S.case(study, cid).set_required(mode, value)
    return f


def both(*fs):
    def f(S):
        for g in fs:
            g(S)
    return f


def drop(study):
    return lambda S: S.pop(study)


def fail_case(study, cid=None):
    return lambda S: S.case(study, cid).fail("synthetic: the eigen solve failed")


def recovery(study, cid, mode, kind, v):
    def f(S):
        c = S.case(study, cid).uncross(mode, kind)
        c.cross(mode, kind, v, frequency=0.0 if kind.startswith("divergence") else None)
    return f


F05, F06, F07, F08 = ("fig05_cantilever_no_blowing", "fig06_cantilever_high_blowing",
                      "fig07_aircraft_no_blowing", "fig08_aircraft_high_blowing")
F09, F10, F11, F12 = "fig09_cantilever_sweep", "fig10_aircraft_sweep_at_cg", "fig11_pitch_inertia", "fig12_tail"
R08, R09 = "r08_mass_and_wing_position", "r09_static_stability"
UNBLOWN = "unblown_pitch_rate"


def t1_first(value):
    def f(S):
        c = S.case(F05)
        c.damping["1T"] = np.linspace(value, 0.09, c.velocity.size)
    return f


def t1_ratio(ratio):
    def f(S):
        c = S.case(F05)
        c.frequency["1T"] = np.full(c.velocity.size, ratio * syn.NATURAL["1B"])
    return f


def r2_1t_shift(dz):
    def f(S):
        S.case(F06, UNBLOWN).damping["1T"] = S.case(F05).damping["1T"] + dz
    return f


def r2_freq(change):
    def f(S):
        c = S.case(F06, UNBLOWN)
        c.frequency["1B"] = np.full(c.velocity.size, syn.NATURAL["1B"] * (1 + change))
    return f


def bff(v, freq=15.0):
    def f(S):
        S.case(F07).uncross("SP", "flutter_onset").cross("SP", "flutter_onset", v, frequency=freq)
    return f


def r09_state(cid, state):
    def f(S):
        c = S.case(R09, cid).uncross("SP")
        if state == "static":
            c.cross("SP", "divergence_onset", 80, frequency=0.0, at_start=True)
        elif state == "dynamic":
            c.cross("SP", "flutter_onset", 80, frequency=2.0, at_start=True)
    return f


def r7_plus45(i1, i05, i025, m05, m025):
    def f(S):
        for cid, v in (("inertia_1", i1), ("inertia_0.5", i05), ("inertia_0.25", i025), ("mass_0.5", m05), ("mass_0.25", m025)):
            S.case(F11, cid + "_sweep=45").set_required("1B", v)
    return f


SCENARIOS = [
    # -- every verdict of every claim
    ("R1 nominal", "R1", R, None),
    ("R1 1T not nearly zero at the start", "R1", P, t1_first(0.02)),
    ("R1 2B unstable and 1T falling", "R1", N, both(lambda S: S.case(F05).least.update({"2B": -0.001}),
                                                 lambda S: S.case(F05).damping.update({"1T": np.linspace(0.09, 0.002, 95)}))),
    ("R1 no file", "R1", D, drop(F05)),
    ("R2 recovery at 600 ft/s", "R2", P, recovery(F06, UNBLOWN, "1B", "flutter_recovery", 600)),
    ("R2 no CC flutter", "R2", N, lambda S: S.case(F06, UNBLOWN).uncross("1B")),
    ("R2 failed case", "R2", D, fail_case(F06, UNBLOWN)),
    ("R3 SP divergence before 700 ft/s", "R3", P, lambda S: S.case(F07).cross("SP", "divergence_onset", 500, frequency=0.0)),
    ("R3 no BFF", "R3", N, lambda S: S.case(F07).uncross("SP")),
    ("R3 no file", "R3", D, drop(F07)),
    ("R3 without the sensitivity study", "R3", R, drop("r03_bff_sensitivity")),
    ("R4 SP recovery at 600 ft/s", "R4", P, recovery(F08, None, "SP", "divergence_recovery", 600)),
    ("R4 no 1B or SP instability", "R4", N, lambda S: S.case(F08).uncross("1B").uncross("SP")),
    ("R4 failed case", "R4", D, fail_case(F08)),
    ("R5 aft weaker than forward only", "R5", P, req(F09, "sweep=45", 0.295)),
    ("R5 aft the most unstable", "R5", N, req(F09, "sweep=45", 0.40)),
    ("R5 no file", "R5", D, drop(F09)),
    ("R6 reduction 80 %", "R6", P, req(F10, "sweep=45", 0.03)),
    ("R6 aft not weakest, freedom strengthens", "R6", N, both(req(F10, "sweep=45", 0.5), req(F10, "sweep=-45", 0.2))),
    ("R6 case missing from an incomplete file", "R6", D,
     both(lambda S: S[F10].pop(), lambda S: S.complete.update({F10: False}))),
    ("R7 8 % at half inertia", "R7", P, r7_plus45(0.09, 0.08, 0.03, 0.085, 0.06)),
    ("R7 +45 not falling", "R7", N, r7_plus45(0.03, 0.04, 0.06, 0.05, 0.045)),
    ("R7 no file", "R7", D, drop(F11)),
    ("R8 forward root worse", "R8", P, req(R08, "fwd_1.5", 0.27)),
    ("R8 every statement contradicted", "R8", N,
     both(req(R08, "cg_inertia_0.5", 0.2), req(R08, "cg_mass_0.5", 0.2), req(R08, "fwd_3", 0.3), req(R08, "aft_6", 0.3))),
    ("R8 failed reference case", "R8", D, fail_case(R08, "cg")),
    ("R9 blown aft static turned stable", "R9", P, r09_state("blown_sweep=45", "stable")),
    ("R9 every state wrong", "R9", N, both(r09_state("unblown_sweep=-45", "stable"), r09_state("unblown_sweep=45", "static"),
                                          r09_state("blown_sweep=45", "dynamic"), r09_state("blown_sweep=-45", "static"))),
    ("R9 no file", "R9", D, drop(R09)),
    ("R10 forward-swept changed by 20 %", "R10", P, req(F12, "tail_aft_sweep=-45", 0.324)),
    ("R10 tail does not weaken aft-swept", "R10", N, req(F12, "tail_aft_sweep=45", 0.08)),
    ("R10 no file", "R10", D, drop(F12)),
    ("R11 +45 stronger free-free", "R11", P, req(F10, "sweep=45", 0.2)),
    ("R11 every pair stronger", "R11", N, both(req(F08, None, 0.3), req(F10, "sweep=-45", 0.31), req(F10, "sweep=0", 0.30),
                                               req(F10, "sweep=45", 0.2))),
    ("R11 no file", "R11", D, drop(F08)),
    # -- boundaries: just inside (expected reproduced) and just outside each numeric threshold
    ("R1 1T 0.0049 at the start", "R1", R, t1_first(0.0049)),
    ("R1 1T 0.0051 at the start", "R1", P, t1_first(0.0051)),
    ("R1 1T/1B 5.1", "R1", R, t1_ratio(5.1)),
    ("R1 1T/1B 4.9", "R1", P, t1_ratio(4.9)),
    ("R2 recovery 455", "R2", R, recovery(F06, UNBLOWN, "1B", "flutter_recovery", 455)),
    ("R2 recovery 545", "R2", R, recovery(F06, UNBLOWN, "1B", "flutter_recovery", 545)),
    ("R2 recovery 445", "R2", P, recovery(F06, UNBLOWN, "1B", "flutter_recovery", 445)),
    ("R2 recovery 555", "R2", P, recovery(F06, UNBLOWN, "1B", "flutter_recovery", 555)),
    ("R2 1T shifted 0.0098", "R2", R, r2_1t_shift(0.0098)),
    ("R2 1T shifted 0.0102", "R2", P, r2_1t_shift(0.0102)),
    ("R2 1B frequency -4.9 %", "R2", R, r2_freq(-0.049)),
    ("R2 1B frequency -5.1 %", "R2", P, r2_freq(-0.051)),
    ("R3 BFF 710", "R3", R, bff(710)),
    ("R3 BFF 890", "R3", R, bff(890)),
    ("R3 BFF 690", "R3", N, bff(690)),
    ("R3 BFF 910", "R3", N, bff(910)),
    ("R3 BFF at 1.45 x 1B", "R3", R, bff(800, 1.45 * 19.4)),
    ("R3 BFF at 1.55 x 1B", "R3", N, bff(800, 1.55 * 19.4)),  # not BFF: the core check fails
    ("R3 1B onset at 850 ft/s, 1.45 x 1B (BFF)", "R3", R, lambda S: S.case(F07).cross("1B", "flutter_onset", 850, frequency=1.45 * 19.4)),
    ("R3 1B onset at 850 ft/s, 1.55 x 1B (not BFF)", "R3", P, lambda S: S.case(F07).cross("1B", "flutter_onset", 850, frequency=1.55 * 19.4)),
    ("R3 SP divergence at 705", "R3", R, lambda S: S.case(F07).cross("SP", "divergence_onset", 705, frequency=0.0)),
    ("R3 SP divergence at 695", "R3", P, lambda S: S.case(F07).cross("SP", "divergence_onset", 695, frequency=0.0)),
    ("R4 ratio 0.71", "R4", R, req(F08, None, 0.71 * 0.29)),
    ("R4 ratio 0.99", "R4", R, req(F08, None, 0.99 * 0.29)),
    ("R4 ratio 0.69", "R4", P, req(F08, None, 0.69 * 0.29)),
    ("R4 ratio 1.01", "R4", P, req(F08, None, 1.01 * 0.29)),
    ("R4 SP recovery 355", "R4", R, recovery(F08, None, "SP", "divergence_recovery", 355)),
    ("R4 SP recovery 445", "R4", R, recovery(F08, None, "SP", "divergence_recovery", 445)),
    ("R4 SP recovery 345", "R4", P, recovery(F08, None, "SP", "divergence_recovery", 345)),
    ("R4 SP recovery 455", "R4", P, recovery(F08, None, "SP", "divergence_recovery", 455)),
    ("R4 1B recovery 455", "R4", R, recovery(F08, None, "1B", "flutter_recovery", 455)),
    ("R4 1B recovery 545", "R4", R, recovery(F08, None, "1B", "flutter_recovery", 545)),
    ("R4 1B recovery 445", "R4", P, recovery(F08, None, "1B", "flutter_recovery", 445)),
    ("R4 1B recovery 555", "R4", P, recovery(F08, None, "1B", "flutter_recovery", 555)),
    ("R5 ratios 0.99", "R5", R, both(req(F09, "sweep=45", 0.99 * 0.29))),
    ("R5 ratio to straight 1.01", "R5", P, req(F09, "sweep=45", 1.01 * 0.29)),
    ("R5 ratio to forward 0.99", "R5", R, both(req(F09, "sweep=0", 0.32), req(F09, "sweep=45", 0.99 * 0.30))),
    ("R5 ratio to forward 1.01", "R5", P, both(req(F09, "sweep=0", 0.32), req(F09, "sweep=45", 1.01 * 0.30))),
    ("R6 reduction 31 %", "R6", R, req(F10, "sweep=45", 0.69 * 0.15)),
    ("R6 reduction 69 %", "R6", R, req(F10, "sweep=45", 0.31 * 0.15)),
    ("R6 reduction 29 %", "R6", P, req(F10, "sweep=45", 0.71 * 0.15)),
    ("R6 reduction 71 %", "R6", P, req(F10, "sweep=45", 0.29 * 0.15)),
    ("R6 straight ratio 0.99", "R6", R, req(F10, "sweep=0", 0.99 * 0.29)),
    ("R6 straight ratio 1.01", "R6", P, req(F10, "sweep=0", 1.01 * 0.29)),
    ("R7 quarter inertia 0.79", "R7", R, r7_plus45(0.06, 0.049, 0.0474, 0.055, 0.05)),
    ("R7 quarter inertia 0.81", "R7", P, r7_plus45(0.06, 0.0495, 0.0486, 0.055, 0.05)),
    ("R7 half inertia 3.05 %", "R7", R, r7_plus45(0.06, 0.0305, 0.02, 0.05, 0.045)),
    ("R7 half inertia 4.95 %", "R7", R, r7_plus45(0.07, 0.0495, 0.03, 0.06, 0.045)),
    ("R7 half inertia 2.95 %", "R7", P, r7_plus45(0.06, 0.0295, 0.02, 0.05, 0.045)),
    ("R7 half inertia 5.05 %", "R7", P, r7_plus45(0.07, 0.0505, 0.03, 0.06, 0.045)),
    ("R8 mass -4.9 %", "R8", R, req(R08, "cg_mass_0.25", 0.26 * 0.951)),
    ("R8 mass -5.1 %", "R8", P, req(R08, "cg_mass_0.25", 0.26 * 0.949)),
    ("R8 inertia +4.9 %", "R8", R, req(R08, "cg_inertia_0.5", 0.26 * 1.049)),
    ("R8 inertia +5.1 %", "R8", P, req(R08, "cg_inertia_0.5", 0.26 * 1.051)),
    ("R10 aft-swept -10.2 %", "R10", R, req(F12, "tail_aft_sweep=45", 0.075 * 0.898)),
    ("R10 aft-swept -9.8 %", "R10", N, req(F12, "tail_aft_sweep=45", 0.075 * 0.902)),
    ("R10 forward-swept +9.8 %", "R10", R, req(F12, "tail_aft_sweep=-45", 0.27 * 1.098)),
    ("R10 forward-swept -10.2 %", "R10", P, req(F12, "tail_aft_sweep=-45", 0.27 * 0.898)),
    ("R11 ratio 0.99", "R11", R, req(F08, None, 0.99 * 0.29)),
    ("R11 ratio 1.01", "R11", P, req(F08, None, 1.01 * 0.29)),
    ("R11 -45 deg ratio 0.99", "R11", R, req(F10, "sweep=-45", 0.99 * 0.30)),
    ("R11 -45 deg ratio 1.01", "R11", P, req(F10, "sweep=-45", 1.01 * 0.30)),
    ("R11 0 deg ratio 0.99", "R11", R, req(F10, "sweep=0", 0.99 * 0.29)),
    ("R11 0 deg ratio 1.01", "R11", P, req(F10, "sweep=0", 1.01 * 0.29)),
    ("R11 +45 deg ratio 0.99", "R11", R, req(F10, "sweep=45", 0.99 * 0.15)),
    ("R11 +45 deg ratio 1.01", "R11", P, req(F10, "sweep=45", 1.01 * 0.15)),
]


def fingerprint(S, name):
    return pickle.dumps((S[name], S.complete.get(name, True), S.commit.get(name)))


def run_scenarios(root, claims):
    """Each scenario's Results: the nominal files, with the studies its mutation changed (or
    dropped) written and read again (writing all twelve files per scenario is most of the time)."""
    base_folder = os.path.join(root, "nominal_files")
    S0 = syn.nominal()
    S0.write(base_folder)
    base = mr.Results(base_folder)
    loaded = []
    for name, claim, want, mutate in SCENARIOS:
        S = syn.nominal()
        if mutate:
            mutate(S)
        folder = os.path.join(root, "s%03d" % len(loaded))
        os.makedirs(folder)
        results = copy.copy(base)
        results.folder, results.studies, results.errors = folder, dict(base.studies), {}
        for study in S0:
            if study not in S:
                results.studies.pop(study)
            elif fingerprint(S, study) != fingerprint(S0, study):
                path = syn.write_study(folder, study, S[study], complete=S.complete.get(study, True),
                                       commit=S.commit.get(study, "0" * 40))
                results.studies[study] = mr.Study(path)
        loaded.append((name, claim, want, results))
    return loaded


def verdicts(results, claims):
    return {r.claim["id"]: r for r in mr.evaluate(results, claims)}


def test_scenarios(loaded, claims):
    ok = 0
    for name, claim, want, results in loaded:
        got = verdicts(results, claims)[claim].verdict
        ok += expect(got == want, "%s: %s is '%s', expected '%s'" % (name, claim, got, want))
    nominal = verdicts(loaded[0][3], claims)
    for cid, r in nominal.items():
        expect(r.verdict == R, "nominal files: %s is '%s', expected reproduced" % (cid, r.verdict))
    # every claim reaches every verdict
    reached = {c["id"]: {R} for c in claims}  # the nominal files
    for name, claim, want, _ in loaded:
        reached.setdefault(claim, set()).add(want)
    for c in claims:
        expect(reached.get(c["id"]) == set(mr.VERDICTS), "%s: scenarios reach %s" % (c["id"], sorted(reached.get(c["id"], ()))))
    print("scenarios: %d of %d verdicts as expected" % (ok, len(loaded)))


def numeric_thresholds(claims):
    """(claim index, check index, path, value) of every nonzero number a verdict depends on."""
    out = []
    for i, c in enumerate(claims):
        for j, k in enumerate(c["checks"]):
            (op, bound), = k["expect"].items()
            if isinstance(bound, list):
                out += [(i, j, ("expect", op, n), b) for n, b in enumerate(bound) if b]
            elif isinstance(bound, (int, float)) and not isinstance(bound, bool) and bound:
                out.append((i, j, ("expect", op, None), bound))
            if k["metric"].get("frequency_limit"):
                out.append((i, j, ("metric", "frequency_limit", None), k["metric"]["frequency_limit"]))
    return out


def perturbed(claims, i, j, path, factor):
    c = copy.deepcopy(claims)
    k = c[i]["checks"][j]
    where, key, n = path
    if n is None:
        k[where][key] = k[where][key] * factor
    else:
        k[where][key][n] = k[where][key][n] * factor
    return c


def test_thresholds_pinned(loaded, claims):
    """Each numeric threshold moved by +-5 % changes some expected verdict of its claim."""
    loose = []
    thresholds = numeric_thresholds(claims)
    for i, j, path, value in thresholds:
        cid = claims[i]["id"]
        mine = [x for x in loaded if x[1] == cid]
        for factor in (0.95, 1.05):
            c = perturbed(claims, i, j, path, factor)
            changed = any(verdicts(res, c)[cid].verdict != want for _, _, want, res in mine)
            if not changed:
                loose.append("%s check '%s' %s = %s x %.2f" % (cid, claims[i]["checks"][j]["name"], path[1], value, factor))
    expect(not loose, "thresholds no scenario pins: " + "; ".join(loose))
    print("thresholds: %d numeric thresholds, each moved by -5 %% and +5 %% changes an expected verdict: %s"
          % (len(thresholds), "yes" if not loose else "NO for %d" % len(loose)))


def report_of(S, root, name, claims_path=CLAIMS_PATH):
    folder = os.path.join(root, name)
    S.write(folder)
    out, js = os.path.join(folder, "REPORT.md"), os.path.join(folder, "report.json")
    rc = mr.main(["--results", folder, "--plots", "", "--claims", claims_path, "-o", out, "--json", js])
    expect(rc == 0, "%s: make_report exit %d" % (name, rc))
    with open(out) as f, open(js) as g:
        return f.read(), json.load(g)


def claim_json(js, cid):
    return next(c for c in js["claims"] if c["id"] == cid)


def test_reasons_and_flags(root):
    # R5: the reason depends on the computed constant-C_mu ordering.
    S = syn.nominal()
    S.case(F09, "sweep=45").set_required("1B", 0.40)            # not reproduced at constant pressure ratio
    text, js = report_of(S, root, "r5_cmu_not_weakest")          # nominal constant C_mu: +45 most unstable
    reasons = " ".join(claim_json(js, "R5")["reasons"])
    expect("at constant C_mu the aft-swept wing is not the weakest either" in reasons, "R5 reason, C_mu not weakest: " + reasons)
    expect("+45 deg 0.9800 > +0 deg 0.5300 > -45 deg 0.4300" in reasons, "R5 reason gives the computed ordering: " + reasons)
    S.case("r05_sweep_sensitivity", "constant_cmu_sweep=45").set_required("1B", 0.2)
    text, js = report_of(S, root, "r5_cmu_weakest")
    reasons = " ".join(claim_json(js, "R5")["reasons"])
    expect("at constant C_mu the aft-swept wing is the weakest, as the paper finds" in reasons, "R5 reason, C_mu weakest: " + reasons)
    expect("+45 deg 1.558" in reasons or "+45 deg 1.559" in reasons, "R5 reason gives C_mu at the first airspeed: " + reasons)
    del S["r05_sweep_sensitivity"]
    text, js = report_of(S, root, "r5_no_cmu")
    reasons = " ".join(claim_json(js, "R5")["reasons"])
    expect("constant-C_mu study (r05_sweep_sensitivity) is not available" in reasons, "R5 reason without r05: " + reasons)
    # A reproduced claim prints no reason.
    text, js = report_of(syn.nominal(), root, "nominal")
    expect(all(not c["reasons"] for c in js["claims"]), "nominal: no reasons")
    expect("none" in text.split("Cases with flagged tracking, notes or solver fallbacks")[1][:80], "nominal: no flagged cases")
    # Flagged tracking of 1B in the case R2 rests on: named, with the verdict without it.
    S = syn.nominal()
    S.case(F06, UNBLOWN).flagged = {"1B": [10, 11, 12]}
    S.case(F05).notes = ["airfoil table lookups clamped to the grid at 3 airspeeds from 60 to 80"]
    text, js = report_of(S, root, "flagged")
    r2 = claim_json(js, "R2")
    expect(r2["verdict"] == R and r2["verdict_without_flagged"] == D, "R2 flagged: verdict %s, without flagged %s" % (r2["verdict"], r2["verdict_without_flagged"]))
    expect("fig06_cantilever_high_blowing/unblown_pitch_rate: 1B tracking ambiguous at 3 airspeed(s)" in text, "R2 flagged case named")
    expect("without the checks that use them the verdict would be **no data**" in text, "R2 flag effect stated")
    r1 = claim_json(js, "R1")
    expect(r1["verdict_without_flagged"] == D and "note: airfoil table lookups clamped" in text, "R1 note named, effect no data")
    # A solver fallback in the case R2 rests on is named like flagged tracking; none is not.
    S = syn.nominal()
    S.case(F06, UNBLOWN).eigen_steps = 0
    text, js = report_of(S, root, "no_fallback")
    expect(claim_json(js, "R2")["verdict_without_flagged"] == R and "solver fallback:" not in text,
           "R2 with solver_eigen_steps = 0: not flagged")
    S.case(F06, UNBLOWN).eigen_steps = 2
    text, js = report_of(S, root, "fallback")
    r2 = claim_json(js, "R2")
    expect(r2["verdict"] == R and r2["verdict_without_flagged"] == D, "R2 fallback: verdict %s, without flagged %s" % (r2["verdict"], r2["verdict_without_flagged"]))
    expect("fig06_cantilever_high_blowing/unblown_pitch_rate: solver fallback: 2 continuation step(s)" in text, "R2 fallback case named")
    # Another build's case (from the cache) is named.
    S = syn.nominal()
    S.case(F09, "sweep=0").git_commit = "f" * 40
    text, js = report_of(S, root, "other_build")
    expect("- ccflutter 0.1.0, commit %s: 1 case(s): fig09_cantilever_sweep (1)" % ("f" * 40) in text, "other build named in the file list")
    expect("Computed by another build than their file's (from the cache): ccflutter 0.1.0, %s: 1 case(s) (fig09_cantilever_sweep/sweep=0)"
           % ("f" * 12) in text, "other build named at R5")
    # Failed cases and unreadable files are listed; a claim that needs them has no data, saying why.
    S = syn.nominal()
    S.case(F08).fail("eigen solve of the state matrix failed")
    text, js = report_of(S, root, "failed")
    expect("fig08_aircraft_high_blowing/fig08_aircraft_high_blowing: eigen solve of the state matrix failed" in text, "failed case listed")
    expect(any("case fig08_aircraft_high_blowing/fig08_aircraft_high_blowing failed" in k["reason"] for k in claim_json(js, "R4")["checks"]),
           "R4 check says the case failed")
    folder = os.path.join(root, "unreadable")
    syn.nominal().write(folder)
    with open(os.path.join(folder, F12 + ".h5"), "w") as f:
        f.write("not HDF5")
    out = os.path.join(folder, "REPORT.md")
    expect(mr.main(["--results", folder, "--plots", "", "-o", out, "--json", out + ".json"]) == 0, "unreadable file: exit 0")
    with open(out + ".json") as f:
        js = json.load(f)
    expect(claim_json(js, "R10")["verdict"] == D, "unreadable fig12: R10 no data")
    expect(any("unreadable result file" in k["reason"] for k in claim_json(js, "R10")["checks"]), "unreadable file reason")
    # The counts are per kind: R1, R2, R4 calibrated, the rest predicted.
    expect(js["counts"]["calibrated"][R] + js["counts"]["calibrated"][P] + js["counts"]["calibrated"][N] + js["counts"]["calibrated"][D] == 3,
           "three calibrated claims")
    # No number in a report of synthetic files comes from the real study: nothing says 1000 ft/s
    # unless the files go there; with a sweep to 900 ft/s the spans say 900.
    S = syn.nominal()
    for cases in S.values():
        for c in cases:
            c.velocity = np.linspace(c.velocity[0], 900.0, c.velocity.size)
    text, _ = report_of(S, root, "to900")
    expect("1000 ft/s" not in text.replace("1000 ft/s:", ""), "a sweep to 900 ft/s: no '1000 ft/s' in the report")
    expect("60-900 ft/s" in text, "a sweep to 900 ft/s: spans computed from the files")


def test_bad_claims(root):
    path = os.path.join(root, "bad_claims.yaml")
    with open(path, "w") as f:
        f.write("claims:\n  - {id: X, figure: f, title: t, paper: p, checks: [{name: only, core: true, "
                "metric: {kind: nonsense}, expect: {roughly: 1}, source: {}}]}\n")
    rc = mr.main(["--results", root, "--claims", path, "-o", os.path.join(root, "x.md")])
    expect(rc == 2, "a claims file with one check, an unknown metric and no source: exit 2 (got %d)" % rc)


def test_real_file(ccflutter, path):
    """The reader against a file of the C++ writer: every case, crossing and required damping as
    `ccflutter summary --json` reports them."""
    st = mr.Study(path)
    js = json.loads(subprocess.run([ccflutter, "summary", "--json", path], check=True, capture_output=True, text=True).stdout)
    expect(len(js["cases"]) == len(st.cases) > 0, "real file: case count")
    for c in js["cases"]:
        mine = st.cases[c["id"]]
        expect([m["label"] for m in c["modes"]] == mine.labels, "real file %s: mode labels" % c["id"])
        for m in c["min_damping"]:
            expect(abs(mine.required(m["mode"]) - m["required_structural_damping"]) < 1e-12, "real file %s: required %s" % (c["id"], m["mode"]))
        got = [(x["mode"], x["kind"], round(x["velocity"], 6), x["at_start"]) for x in mine.crossings]
        want = [(x["mode"], x["kind"], round(x["velocity"], 6), bool(x.get("at_sweep_start"))) for x in c["crossings"]]
        expect(got == want, "real file %s: crossings" % c["id"])
        expect(mine.git_commit and mine.software_version, "real file %s: per-case provenance" % c["id"])
    print("real file: %s, %d cases read as ccflutter summary reports them" % (os.path.basename(path), len(st.cases)))


def main():
    claims = mr.load_claims(CLAIMS_PATH)
    root = tempfile.mkdtemp(prefix="test_make_report.")
    try:
        loaded = run_scenarios(root, claims)
        test_scenarios(loaded, claims)
        test_thresholds_pinned(loaded, claims)
        test_reasons_and_flags(root)
        test_bad_claims(root)
        if len(sys.argv) == 3:
            test_real_file(sys.argv[1], sys.argv[2])
    finally:
        shutil.rmtree(root, ignore_errors=True)
    for f in failures:
        print("FAIL: " + f, file=sys.stderr)
    print("test_make_report: %s (%d failure(s))" % ("OK" if not failures else "FAILED", len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

"""Small synthetic result files in the ccflutter schema (docs/DESIGN.md §5), written with h5py, for
the tests of scripts/make_report.py. A study is a list of Case specs; nominal() builds the twelve
paper studies with values that make every claim of scripts/claims.yaml reproduced, each value a
stated margin inside its threshold, so that a scenario can move one value across a threshold.
"""

import copy
import os

import h5py
import numpy as np
import yaml

SPEED_OF_SOUND = 1116.45  # ft/s, ISA sea level
NATURAL = {"SP": 0.0, "1B": 19.4, "2B": 60.0, "1T": 190.0}  # rad/s
CANTILEVER = ["1B", "2B", "1T"]
AIRCRAFT = ["SP", "1B", "2B", "1T"]


class Case:
    """One case: curves default to constant damping 0.02 and the natural frequencies."""

    def __init__(self, cid, labels, v0=60.0, sweep=0.0, blowing=None):
        self.id, self.labels = cid, list(labels)
        self.velocity = np.linspace(v0, 1000.0, 95 if v0 == 60.0 else 93)
        n = self.velocity.size
        self.damping = {m: np.full(n, 0.02) for m in labels}
        self.frequency = {m: np.full(n, NATURAL[m]) for m in labels}
        self.natural = {m: NATURAL[m] for m in labels}
        self.crossings = []   # dicts: mode, kind, velocity, frequency, at_start
        self.required = {}    # mode -> required structural damping (its least damping is -required)
        self.least = {}       # mode -> least damping (overrides the curve's minimum)
        self.status, self.message = "ok", ""
        self.notes, self.flagged = [], {}  # flagged: mode -> indices of flagged airspeeds
        self.eigen_steps = None  # solver_eigen_steps attribute (None: not written)
        self.git_commit = self.software_version = None  # None: the file's
        self.config = {"units": "US", "wing": {"sweep": sweep,
                                               "blowing": blowing or {"schedule": "constant_pressure_ratio", "cmu_mach2": 0.004}},
                       "aero": {"pitch_rate_moment": "unblown"}}

    def cross(self, mode, kind, velocity, frequency=None, at_start=False):
        self.crossings.append(dict(mode=mode, kind=kind, velocity=float(velocity),
                                   frequency=float(NATURAL[mode] if frequency is None else frequency),
                                   at_start=at_start))
        return self

    def uncross(self, mode, kind=None):
        self.crossings = [x for x in self.crossings if not (x["mode"] == mode and (kind is None or x["kind"] == kind))]
        return self

    def set_required(self, mode, value):
        self.required[mode] = float(value)
        return self

    def fail(self, message="synthetic failure"):
        self.status, self.message = "failed", message
        return self


def write_study(folder, name, cases, complete=True, commit="0" * 40, version="0.1.0"):
    path = os.path.join(folder, name + ".h5")
    with h5py.File(path, "w") as f:
        a = f.attrs
        a["schema"], a["schema_version"] = "ccflutter", "1.0"
        a["software_version"], a["git_commit"] = version, commit
        a["created_utc"], a["command_line"] = "2026-01-01T00:00:00Z", "synthetic"
        a["n_cases"], a["n_failed"] = len(cases), sum(1 for c in cases if c.status != "ok")
        a["complete"], a["study_name"] = 1 if complete else 0, name
        f.create_group("provenance")["study_yaml"] = np.bytes_("study: %s\n" % name)
        st = f.create_group("study")
        st["case_id"] = np.array([c.id.encode() for c in cases], dtype="S")
        st["case_key"] = np.array([b"0" * 64 for c in cases], dtype="S")
        st["status"] = np.array([c.status.encode() for c in cases], dtype="S")
        g_cases = f.create_group("cases")
        for index, c in enumerate(cases):
            write_case(g_cases.create_group(c.id.replace("/", "%2F")), c, index, commit, version)
    return path


def write_case(g, c, index, commit, version):
    a = g.attrs
    a["id"], a["index"], a["key"] = c.id, index, "0" * 64
    a["status"], a["message"], a["units"] = c.status, c.message, "US"
    a["software_version"] = c.software_version or version
    a["git_commit"] = c.git_commit or commit
    if c.eigen_steps is not None:
        a["solver_eigen_steps"] = c.eigen_steps
    g["config_yaml"] = np.bytes_(yaml.safe_dump(c.config).encode())
    v = c.velocity if c.status == "ok" else np.zeros(0)
    labels = c.labels if c.status == "ok" else []
    g["velocity"] = v
    g["mach"] = v / SPEED_OF_SOUND
    damping = np.column_stack([c.damping[m] for m in labels]) if labels else np.zeros((0, 0))
    frequency = np.column_stack([c.frequency[m] for m in labels]) if labels else np.zeros((0, 0))
    omega = np.abs(frequency)
    g["eigenvalue"] = -damping * omega + 1j * frequency
    g["damping"], g["frequency"] = damping, frequency
    g["mode_label"] = np.array([m.encode() for m in labels], dtype="S2")
    g["natural_frequency"] = np.array([c.natural[m] for m in labels], dtype=float)
    g["tracking_confidence"] = np.ones_like(damping)
    flags = np.zeros(damping.shape, dtype=np.int8)
    for m, idx in c.flagged.items():
        flags[list(idx), labels.index(m)] = 1
    g["tracking_flagged"] = flags
    xdt = np.dtype([("mode", "S2"), ("kind", "S19"), ("velocity", "<f8"), ("frequency", "<f8"), ("mach", "<f8"),
                    ("damping_threshold", "<f8"), ("at_sweep_start", "i1")])
    rows = [(x["mode"].encode(), x["kind"].encode(), x["velocity"], x["frequency"], x["velocity"] / SPEED_OF_SOUND,
             0.0, 1 if x["at_start"] else 0) for x in (c.crossings if c.status == "ok" else [])]
    g["crossings"] = np.array(rows, dtype=xdt)
    mdt = np.dtype([("mode", "S2"), ("damping", "<f8"), ("velocity", "<f8"), ("required_structural_damping", "<f8")])
    rows = []
    for j, m in enumerate(labels):
        k = int(np.argmin(c.damping[m]))
        least = c.least.get(m, -c.required[m] if c.required.get(m, 0) > 0 else float(c.damping[m][k]))
        rows.append((m.encode(), least, float(v[k]), c.required.get(m, max(0.0, -least))))
    g["min_damping"] = np.array(rows, dtype=mdt)
    g["notes"] = np.array([n.encode() for n in c.notes], dtype="S") if c.notes else np.zeros(0, dtype="S1")


class Studies(dict):
    """study name -> list of Case; plus per-study file attributes."""

    def __init__(self):
        super().__init__()
        self.complete, self.commit = {}, {}

    def case(self, study, cid=None):
        cases = self[study]
        if cid is None:
            return cases[0]
        for c in cases:
            if c.id == cid:
                return c
        raise KeyError("%s/%s" % (study, cid))

    def write(self, folder):
        os.makedirs(folder, exist_ok=True)
        for name, cases in self.items():
            write_study(folder, name, cases, complete=self.complete.get(name, True),
                        commit=self.commit.get(name, "0" * 40))

    def copy(self):
        return copy.deepcopy(self)


def sweeps(prefix, labels, values, v0=80.0, blowing=None):
    out = []
    for s, req in values.items():
        c = Case("%ssweep=%d" % (prefix, s), labels, v0=v0, sweep=s, blowing=blowing)
        c.set_required("1B", req).cross("1B", "flutter_onset", v0, at_start=True).cross("1B", "flutter_recovery", 600)
        out.append(c)
    return out


def nominal():
    """Every claim reproduced. The comments give each value's margin to its threshold."""
    S = Studies()
    # R1: 1T damping 0.002 -> 0.09 (nearly zero <= 0.005; rising); 1T/1B = 190/19.4 = 9.8 (>= 5)
    c = Case("fig05_cantilever_no_blowing", CANTILEVER)
    c.damping["1T"] = np.linspace(0.002, 0.09, c.velocity.size)
    S["fig05_cantilever_no_blowing"] = [c]
    # R2: 1B onset at the start, recovery 500 (450-550); 1T as unblown (diff 0 < 0.01); 1B -2 % (< 5 %)
    u = Case("unblown_pitch_rate", CANTILEVER).set_required("1B", 0.29)
    u.damping["1T"] = c.damping["1T"].copy()
    u.frequency["1B"] = np.full(u.velocity.size, NATURAL["1B"] * 0.98)
    u.cross("1B", "flutter_onset", 60, at_start=True).cross("1B", "flutter_recovery", 500)
    t = Case("table_pitch_rate", CANTILEVER).set_required("1B", 0.29).set_required("1T", 0.02)
    t.cross("1B", "flutter_onset", 60, at_start=True).cross("1B", "flutter_recovery", 500)
    t.cross("1T", "flutter_onset", 60, at_start=True).cross("1T", "flutter_recovery", 470)
    t.config["aero"]["pitch_rate_moment"] = "table"
    S["fig06_cantilever_high_blowing"] = [u, t]
    # R3: BFF (SP flutter onset at 15 rad/s <= 1.5 x 19.4) at 800 (700-900); SP frequency 0.8 -> 13.5
    c = Case("fig07_aircraft_no_blowing", AIRCRAFT)
    c.frequency["SP"] = np.linspace(0.8, 13.5, c.velocity.size)
    c.cross("SP", "flutter_onset", 800, frequency=15.0)
    S["fig07_aircraft_no_blowing"] = [c]
    sens = []
    for label, v in (("a_3.0Hz", None), ("a_2.0Hz", 800.0)):
        s = Case(label, AIRCRAFT)
        if v:
            s.cross("SP", "flutter_onset", v, frequency=15.0)
        sens.append(s)
    S["r03_bff_sensitivity"] = sens
    # R4: 1B onset at the start, recovery 500; SP divergence at the start, recovery 400 (350-450);
    # required 0.25 / 0.29 = 0.862 (0.7-1.0)
    c = Case("fig08_aircraft_high_blowing", AIRCRAFT).set_required("1B", 0.25)
    c.cross("1B", "flutter_onset", 60, at_start=True).cross("1B", "flutter_recovery", 500)
    c.cross("SP", "divergence_onset", 60, frequency=0.0, at_start=True).cross("SP", "divergence_recovery", 400, frequency=0.0)
    S["fig08_aircraft_high_blowing"] = [c]
    # R5: +45 weakest (0.15 against 0.29 and 0.30)
    S["fig09_cantilever_sweep"] = sweeps("", CANTILEVER, {-45: 0.30, 0: 0.29, 45: 0.15})
    S["r05_sweep_sensitivity"] = (
        sweeps("constant_pressure_", CANTILEVER, {-45: 0.30, 0: 0.29, 45: 0.15})
        + sweeps("constant_cmu_", CANTILEVER, {-45: 0.43, 0: 0.53, 45: 0.98},
                 blowing={"schedule": "constant_cmu", "cmu": 0.0444}))
    # R6: free-free 0.27, 0.27, 0.075: weakest +45; ratios 0.90, 0.93, 0.50 (< 1); +45 reduction 50 %
    # (30-70 %); changes -10 %, -7 %, -50 %: the straight wing's smallest
    S["fig10_aircraft_sweep_at_cg"] = sweeps("", AIRCRAFT, {-45: 0.27, 0: 0.27, 45: 0.075})
    # R7: +45: 0.06, 0.04, 0.03 (falling; 0.03/0.06 = 0.5 <= 0.8; 4 % in 3-5 %); mass 0.05, 0.045;
    # -45: 0.27, 0.25, 0.19; mass 0.26, 0.24
    fig11 = []
    for sweep, inertia, mass in ((45, (0.06, 0.04, 0.03), (0.05, 0.045)), (-45, (0.27, 0.25, 0.19), (0.26, 0.24))):
        for f, r in zip(("1", "0.5", "0.25"), inertia):
            fig11.append(Case("inertia_%s_sweep=%d" % (f, sweep), AIRCRAFT, v0=80.0, sweep=sweep).set_required("1B", r))
        for f, r in zip(("0.5", "0.25"), mass):
            fig11.append(Case("mass_%s_sweep=%d" % (f, sweep), AIRCRAFT, v0=80.0, sweep=sweep).set_required("1B", r))
    S["fig11_pitch_inertia"] = fig11
    # R8: at the CG 0.26; inertia and mass within 2 % (< 5 %); every wing position below 0.26
    values = {"cg": 0.26, "cg_inertia_0.5": 0.259, "cg_inertia_0.25": 0.258, "cg_mass_0.5": 0.257,
              "cg_mass_0.25": 0.255, "fwd_3": 0.25, "fwd_1.5": 0.255, "aft_1.5": 0.255, "aft_3": 0.25, "aft_6": 0.24}
    S["r08_mass_and_wing_position"] = [Case(k, AIRCRAFT).set_required("1B", v) for k, v in values.items()]
    # R9: the four short-period states
    r09 = {k: Case(k, AIRCRAFT, v0=80.0) for k in ("unblown_sweep=-45", "unblown_sweep=45", "blown_sweep=45", "blown_sweep=-45")}
    r09["unblown_sweep=-45"].cross("SP", "divergence_onset", 80, frequency=0.0, at_start=True)
    r09["blown_sweep=45"].cross("SP", "divergence_onset", 80, frequency=0.0, at_start=True)
    r09["blown_sweep=-45"].cross("SP", "flutter_onset", 80, frequency=2.0, at_start=True)
    S["r09_static_stability"] = list(r09.values())
    # R10: +45: 0.075 -> 0.05 with tail and aft wing (-33 %, < -10 %); -45: 0.27 -> 0.275 (+1.9 %, < 10 %)
    fig12 = []
    for sweep, vals in ((45, {"tail_aft": 0.05, "tail_cg": 0.06, "no_tail_aft": 0.065, "no_tail_cg": 0.075}),
                        (-45, {"tail_aft": 0.275, "tail_cg": 0.27, "no_tail_aft": 0.276, "no_tail_cg": 0.27})):
        for k, r in vals.items():
            c = Case("%s_sweep=%d" % (k, sweep), AIRCRAFT, v0=80.0, sweep=sweep).set_required("1B", r)
            if sweep == 45:
                c.cross("SP", "divergence_onset", 80, frequency=0.0, at_start=True)
                c.cross("SP", "divergence_recovery", 660 if k == "tail_aft" else 700, frequency=0.0)
            fig12.append(c)
    S["fig12_tail"] = fig12
    return S

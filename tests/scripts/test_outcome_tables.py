#!/usr/bin/python3
"""`ccflutter table` loads in pandas with one line and its numbers equal `summary --json`.

Usage: test_outcome_tables.py CCFLUTTER FILE.h5|STUDY.yaml ...
A study is run first (--no-cache, into a temporary folder). For every file: the modes and cases
tables as CSV (pandas.read_csv) and JSON, against the per-case summary: first flutter onset and
last recovery per mode (speed, EAS, Mach, frequency), first divergence onset, least damping and
where, required damping, the first instability of each case; and, when the file stores
/study/outcomes (h5py), the stored tables equal the printed ones. Exit 0 when all agree.
"""

import io
import json
import math
import pathlib
import subprocess
import sys
import tempfile

import h5py
import numpy as np
import pandas as pd

failures = []
NA_TEXTS = {"", "null", "NULL", "NA", "N/A", "n/a", "NaN", "nan", "None", "<NA>", "#N/A", "-NaN",
            "-nan", "1.#IND", "1.#QNAN", "#NA", "#N/A N/A", "-1.#IND", "-1.#QNAN"}


def check(ok, what):
    if not ok:
        failures.append(what)


def same(a, b, what, rtol=0.0):
    """Equal numbers (NaN/None equal each other); exact unless rtol is given."""
    a = float("nan") if a is None else float(a)
    b = float("nan") if b is None else float(b)
    ok = (math.isnan(a) and math.isnan(b)) or a == b or (rtol and abs(a - b) <= rtol * abs(b))
    check(ok, f"{what}: {a!r} != {b!r}")


def run(ccflutter, *args):
    r = subprocess.run([ccflutter, *args], capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"ccflutter {' '.join(args)} failed ({r.returncode}): {r.stderr}")
    return r.stdout


def check_file(ccflutter, path):
    # the one line (round_trip: the default parser may miss the last bit of the shortest form)
    modes = pd.read_csv(io.StringIO(run(ccflutter, "table", "--csv", path)), float_precision="round_trip")
    cases = pd.read_csv(io.StringIO(run(ccflutter, "table", "--csv", "--table", "cases", path)),
                        float_precision="round_trip")
    modes_json = json.loads(run(ccflutter, "table", "--json", path))
    summary = json.loads(run(ccflutter, "summary", "--json", path))
    check(len(modes_json["rows"]) == len(modes), f"{path}: JSON and CSV row counts")
    check(len(cases) == len(summary["cases"]), f"{path}: one cases row per case")
    by_case = {c["id"]: c for c in summary["cases"]}
    for _, row in modes.iterrows():
        c = by_case[row["case_id"]]
        where = f"{path} {row['case_id']} {row['mode']}"
        xs = sorted((x for x in c["crossings"] if x["mode"] == row["mode"]),
                    key=lambda x: x["velocity"])
        for kind, column, pick in (("flutter_onset", "flutter_onset", 0),
                                   ("flutter_recovery", "flutter_recovery", -1),
                                   ("divergence_onset", "divergence_onset", 0),
                                   ("divergence_recovery", "divergence_recovery", -1)):
            of_kind = [x for x in xs if x["kind"] == kind]
            x = of_kind[pick] if of_kind else {}
            same(row[column + "_tas"], x.get("velocity"), f"{where} {column}_tas")
            same(row[column + "_eas"], x.get("velocity_eas"), f"{where} {column}_eas")
            same(row[column + "_mach"], x.get("mach"), f"{where} {column}_mach")
            if kind.startswith("flutter"):
                same(row[column + "_frequency"], x.get("frequency"), f"{where} {column}_frequency")
        check(row["flutter_onsets"] == sum(x["kind"] == "flutter_onset" for x in xs),
              f"{where} flutter_onsets")
        md = next(m for m in c["min_damping"] if m["mode"] == row["mode"])
        same(row["min_damping"], md["damping"], f"{where} min_damping")
        same(row["min_damping_tas"], md["velocity"], f"{where} min_damping_tas")
        same(row["min_damping_eas"], md.get("velocity_eas"), f"{where} min_damping_eas")
        same(row["required_structural_damping"], md["required_structural_damping"],
             f"{where} required_structural_damping")
        for key, value in c["parameters"].items():
            if isinstance(value, (int, float)):
                same(row[key], value, f"{where} parameter {key}")
            else:  # pandas reads the texts null, NA, ... as NaN (its default na_values)
                check(str(row[key]) == value or (pd.isna(row[key]) and value in NA_TEXTS),
                      f"{where} parameter {key}: {row[key]!r} != {value!r}")
    for _, row in cases.iterrows():
        c = by_case[row["case_id"]]
        where = f"{path} {row['case_id']}"
        check(row["status"] == c["status"], f"{where} status")
        onsets = sorted((x for x in c["crossings"] if x["kind"].endswith("_onset")),
                        key=lambda x: x["velocity"])
        if c["status"] != "ok":
            continue
        if onsets:
            check(row["first_instability_kind"] == onsets[0]["kind"], f"{where} first kind")
            check(row["first_instability_mode"] == onsets[0]["mode"], f"{where} first mode")
            same(row["first_instability_tas"], onsets[0]["velocity"], f"{where} first tas")
            same(row["first_instability_eas"], onsets[0]["velocity_eas"], f"{where} first eas")
        else:
            check(row["first_instability_kind"] == "none", f"{where} first kind none")
        if c.get("density") is not None:
            same(row["density"], c["density"], f"{where} density")
    with h5py.File(path, "r") as f:
        if "study/outcomes" in f:
            stored = f["study/outcomes/modes"][()]
            check(len(stored) == len(modes), f"{path}: stored modes rows")
            for name in ("flutter_onset_tas", "flutter_onset_eas", "required_structural_damping",
                         "min_damping_tas"):
                a = np.asarray(stored[name], dtype=float)
                b = modes[name].to_numpy(dtype=float)
                check(np.array_equal(a, b, equal_nan=True), f"{path}: stored {name}")
    return len(modes), len(cases)


def main():
    ccflutter, inputs = sys.argv[1], sys.argv[2:]
    with tempfile.TemporaryDirectory() as tmp:
        for item in inputs:
            path = item
            if item.endswith(".yaml"):
                path = str(pathlib.Path(tmp) / (pathlib.Path(item).stem + ".h5"))
                r = subprocess.run([ccflutter, "run", item, "-q", "--no-cache", "-o", path])
                if r.returncode not in (0, 1):
                    raise SystemExit(f"run {item} failed ({r.returncode})")
            n_modes, n_cases = check_file(ccflutter, path)
            print(f"{item}: {n_cases} cases, {n_modes} mode rows: table == summary")
    for f in failures[:40]:
        print("FAIL", f)
    if failures:
        print(f"{len(failures)} mismatches", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

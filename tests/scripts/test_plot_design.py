#!/usr/bin/python3
"""scripts/plot_design.py draws every kind of plot from the outcome tables, with the case id of
every point in the CSV beside the PNG; bad options exit 2.

Usage: test_plot_design.py CCFLUTTER SOURCE_DIR
Runs small studies of the Hodges & Pierce section (milliseconds per case) into a temporary folder.
"""

import csv
import pathlib
import subprocess
import sys
import tempfile

import h5py

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


def main():
    ccflutter, source = sys.argv[1], pathlib.Path(sys.argv[2]).resolve()
    section = source / "tests/data/configs/hodges_pierce.yaml"
    script = source / "scripts/plot_design.py"
    studies = {
        "grid": """sweep:
  product: {section.mass_ratio: [10, 20, 40], section.omega_theta: [80, 100, 120]}
""",
        "search": """sweep:
  product: {section.mass_ratio: [10, 20, 40]}
search: {parameter: section.omega_theta, range: [60, 140], scan: 5, outcome: flutter_onset,
         mode: 1T, target: 200, tolerance: 1e-6}
""",
        "refine": """sweep:
  product: {section.omega_theta: [90, 100, 110, 120]}
refine: {parameter: section.omega_theta, absolute_tolerance: 0.05}
""",
        "envelope": """set: {flight.density: null}
sweep:
  product: {flight.altitude: [0, 2000, 4000, 6000]}
""",
    }
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        files = {}
        for name, body in studies.items():
            yaml = tmp / f"{name}.yaml"
            yaml.write_text(f"study: {name}\nbase: {section}\n{body}")
            files[name] = tmp / f"{name}.h5"
            r = subprocess.run([ccflutter, "run", str(yaml), "-q", "--no-cache", "-o",
                                str(files[name])])
            check(r.returncode == 0, f"run {name}: exit {r.returncode}")
        plots = [
            ("trend", "grid", ["--x", "section.omega_theta", "--by", "section.mass_ratio",
                               "--outcome", "flutter_onset_tas", "--mode", "1T", "--limit", "200"]),
            ("map", "grid", ["--x", "section.omega_theta", "--y", "section.mass_ratio",
                             "--outcome", "first_instability_tas", "--limit", "200"]),
            ("map", "grid", ["--x", "section.omega_theta", "--y", "section.mass_ratio",
                             "--outcome", "required_structural_damping", "--mode", "1T",
                             "--limit", "structural_damping"]),
            ("search", "search", []),
            ("boundary", "refine", []),
            ("envelope", "envelope", ["--limit-eas", "150"]),
        ]
        for k, (kind, name, options) in enumerate(plots):
            png = tmp / f"{kind}_{k}.png"
            r = subprocess.run(["/usr/bin/python3", str(script), kind, str(files[name]), "-o",
                                str(png), *options], capture_output=True, text=True)
            check(r.returncode == 0, f"{kind} {name}: exit {r.returncode}: {r.stderr}")
            check(png.exists() and png.stat().st_size > 5000, f"{kind} {name}: no PNG")
            table = png.with_suffix(".csv")
            check(table.exists(), f"{kind} {name}: no CSV")
            if not table.exists():
                continue
            with h5py.File(files[name], "r") as f:
                ids = {i.decode() for i in f["study/case_id"][()]}
            rows = list(csv.DictReader(open(table)))
            check(len(rows) > 0, f"{kind} {name}: empty CSV")
            for row in rows:
                cid = row.get("case_id", "")
                if cid:
                    check(cid in ids, f"{kind} {name}: case id {cid!r} not in the file")
            check(any(row.get("case_id") for row in rows), f"{kind} {name}: no case ids")
        auto = tmp / "auto"
        r = subprocess.run(["/usr/bin/python3", str(script), "auto", *map(str, files.values()),
                            "-o", str(auto)], capture_output=True, text=True)
        check(r.returncode == 0, f"auto: exit {r.returncode}: {r.stderr}")
        check(len(list(auto.glob("*.png"))) >= 5, f"auto: {sorted(auto.glob('*.png'))}")
        for bad in (["trend", str(files["grid"]), "-o", str(tmp / "x.png"), "--x", "nope",
                     "--outcome", "flutter_onset_tas", "--mode", "1T"],
                    ["search", str(files["grid"]), "-o", str(tmp / "y.png")],
                    ["map", str(tmp / "missing.h5"), "-o", str(tmp / "z.png"), "--x", "a",
                     "--y", "b", "--outcome", "c", "--limit", "1"]):
            r = subprocess.run(["/usr/bin/python3", str(script), *bad], capture_output=True,
                               text=True)
            check(r.returncode == 2, f"{bad[0]} with a bad input: exit {r.returncode} {r.stderr}")
    for f in failures:
        print("FAIL", f)
    print(f"plot_design: {len(plots)} plots and auto, {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

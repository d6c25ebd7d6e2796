#!/usr/bin/python3
"""Check a search study against a dense scan (issue 15 acceptance; not part of make test).

    /usr/bin/python3 tests/scripts/verify_search_dense.py build/ccflutter

Runs studies/design_search_pitch_inertia.yaml and tests/data/design/dense_pitch_inertia_400.yaml
into build/verify_search/ (cache folder results/.cache, as make paper), takes the 45 deg task of the search, interpolates
the dense scan's 1B required damping linearly (and, for reference, by a cubic through the four
nearest points) where it crosses 0.05, and prints the evaluations and the relative differences.
Exit 0 when the search used at most 25 cases for the task, agrees with the linear interpolation
to 1e-4 relative and a rerun computed nothing.
"""

import io
import os
import re
import subprocess
import sys

import numpy as np
import pandas as pd

SEARCH = "studies/design_search_pitch_inertia.yaml"
DENSE = "tests/data/design/dense_pitch_inertia_400.yaml"


def run(ccflutter, study, out):
    r = subprocess.run([ccflutter, "run", study, "-o", out], capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"{study}: exit {r.returncode}: {r.stderr}")
    m = re.search(r"(\d+) cases: (\d+) computed, (\d+) cached, (\d+) failed", r.stderr)
    return int(m.group(2)), int(m.group(3))


def table(ccflutter, path, *args):
    out = subprocess.run([ccflutter, "table", path, "--csv", *args], capture_output=True,
                         text=True, check=True).stdout
    return pd.read_csv(io.StringIO(out), float_precision="round_trip")


def main():
    ccflutter = sys.argv[1] if len(sys.argv) > 1 else "build/ccflutter"
    os.makedirs("build/verify_search", exist_ok=True)
    run(ccflutter, SEARCH, "build/verify_search/search.h5")
    computed, cached = run(ccflutter, SEARCH, "build/verify_search/search.h5")
    search = table(ccflutter, "build/verify_search/search.h5", "--table", "search",
                   "--where", "wing.sweep == 45")
    critical = float(search["critical_value"][0])
    evaluations = int(search["evaluations"][0])
    run(ccflutter, DENSE, "build/verify_search/dense.h5")
    dense = table(ccflutter, "build/verify_search/dense.h5", "--mode", "1B")
    x = dense["fuselage.pitch_inertia"].to_numpy()
    f = dense["required_structural_damping"].to_numpy() - 0.05
    k = int(np.where(np.sign(f[:-1]) != np.sign(f[1:]))[0][0])
    linear = x[k] - f[k] * (x[k + 1] - x[k]) / (f[k + 1] - f[k])
    sl = slice(k - 1, k + 3)
    roots = np.roots(np.polyfit(x[sl] - x[k], f[sl], 3)).real + x[k]
    cubic = float(roots[np.argmin(abs(roots - linear))])
    rel = abs(critical - linear) / linear
    print(f"search: critical pitch inertia {critical!r} ({search['status'][0]}), {evaluations} cases")
    print(f"rerun of the search: {computed} computed, {cached} cached")
    print(f"dense scan of {len(x)}: linear interpolation {linear!r}, relative difference {rel:.3g}")
    print(f"               cubic through 4 points {cubic!r}, relative difference "
          f"{abs(critical - cubic) / cubic:.3g}")
    ok = evaluations <= 25 and rel <= 1e-4 and computed == 0
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Tests of scripts/explore.py without a browser (the browser tests are in tests/browser/):
decimation keeps what is visible, the per-case outcomes equal the file's crossing and
min_damping tables, bad inputs exit 2 with a message, and a hostile study YAML cannot end the
page's script element.

Usage: /usr/bin/python3 tests/scripts/test_explore.py [-v]   (ctest runs it from the source dir)
"""

import contextlib
import io
import json
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

import h5py
import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))
import explore  # noqa: E402

BASELINE = ROOT / "tests" / "regression" / "baselines" / "reg_r09_static_stability.h5"


def run(argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = explore.main(argv)
    return rc, out.getvalue(), err.getvalue()


def page_data(page):
    text = pathlib.Path(page).read_text(encoding="utf-8")
    m = re.search(r'<script type="application/json" id="study-data">(.*?)</script>', text, re.S)
    return text, json.loads(m.group(1))


class Decimation(unittest.TestCase):
    def test_short_curves_are_kept_whole(self):
        n = explore.MAX_POINTS_PER_CURVE
        keep = explore.decimate_indices(n, [np.arange(n, dtype=float)], [np.zeros(n, bool)])
        self.assertEqual(keep.tolist(), list(range(n)))

    def test_long_curves_keep_extremes_switches_and_ends(self):
        n = 40000
        v = np.linspace(0, 1, n)
        zeta = np.sin(7 * v)
        zeta[12345] = -5.0                      # a one-sample dip must survive
        real = np.zeros(n, bool)
        real[30000:30010] = True                # a short stretch of real roots
        keep = explore.decimate_indices(n, [zeta, np.cos(3 * v)], [real])
        self.assertLessEqual(keep.size, explore.MAX_POINTS_PER_CURVE + 4)
        self.assertLess(keep.size, n)
        for j in (0, n - 1, 12345, 29999, 30000, 30009, 30010):
            self.assertIn(j, keep)
        self.assertTrue(np.all(np.diff(keep) > 0))


class Outcomes(unittest.TestCase):
    def test_onsets_recoveries_and_first_instability(self):
        crossings = [
            {"mode": "1B", "kind": "flutter_onset", "velocity": 300.0, "frequency": 20.0,
             "mach": 0.27, "at_sweep_start": 0},
            {"mode": "1B", "kind": "flutter_recovery", "velocity": 400.0},
            {"mode": "1B", "kind": "flutter_onset", "velocity": 500.0, "frequency": 21.0,
             "mach": 0.45, "at_sweep_start": 0},
            {"mode": "1B", "kind": "flutter_recovery", "velocity": 700.0},
            {"mode": "SP", "kind": "divergence_onset", "velocity": 250.0, "at_sweep_start": 0},
            {"mode": "SP", "kind": "divergence_recovery", "velocity": 260.0},
        ]
        min_damping = [{"mode": "1B", "damping": -0.05, "velocity": 450.0,
                        "required_structural_damping": 0.05},
                       {"mode": "SP", "damping": 0.1, "velocity": 80.0,
                        "required_structural_damping": 0.0}]
        o = explore.derive_outcomes(["SP", "1B", "2B"], crossings, min_damping)
        b = o["modes"]["1B"]
        self.assertEqual((b["flutter_onset"], b["flutter_onset_frequency"],
                          b["flutter_onset_mach"]), (300.0, 20.0, 0.27))
        self.assertEqual(b["flutter_recovery"], 700.0)
        self.assertEqual((b["min_damping"], b["min_damping_velocity"], b["required_damping"]),
                         (-0.05, 450.0, 0.05))
        sp = o["modes"]["SP"]
        self.assertEqual((sp["divergence_onset"], sp["divergence_recovery"]), (250.0, 260.0))
        self.assertIsNone(sp["flutter_onset"])
        self.assertIsNone(o["modes"]["2B"]["min_damping"])
        self.assertEqual((o["first"]["mode"], o["first"]["kind"], o["first"]["velocity"]),
                         ("SP", "divergence", 250.0))

    def test_no_crossing_no_instability(self):
        o = explore.derive_outcomes(["1B"], [], [])
        self.assertIsNone(o["first"])
        self.assertIsNone(o["modes"]["1B"]["flutter_onset"])

    def test_page_outcomes_equal_the_file_tables(self):
        data = explore.read_result(BASELINE)
        with h5py.File(BASELINE, "r") as f:
            for c in data["cases"]:
                g = f["cases"][c["id"]]
                onsets = [(r["velocity"], r["mode"].decode()) for r in g["crossings"][()]
                          if r["kind"].decode().endswith("_onset")]
                first = c["outcomes"]["first"]
                if onsets:  # the lowest onset (modes tied there: any of them)
                    v = min(onsets)[0]
                    self.assertEqual(first["velocity"], v)
                    self.assertIn(first["mode"], [m for w, m in onsets if w == v])
                else:
                    self.assertIsNone(first)
                for r in g["min_damping"][()]:
                    o = c["outcomes"]["modes"][r["mode"].decode()]
                    self.assertEqual(o["required_damping"], r["required_structural_damping"])
                labels = [x.decode() for x in g["mode_label"][()]]
                for j, cv in enumerate(c["curves"]):
                    self.assertEqual(cv["mode"], labels[j])
                    np.testing.assert_allclose(cv["damping"], g["damping"][:, j], rtol=1e-6)
        self.assertEqual([s["key"] for s in data["swept"]], ["wing.sweep", "wing.blowing"])
        self.assertEqual(data["swept"][0]["unit"], "deg")


    def test_study_outcome_tables_equal_the_derived_outcomes(self):
        # A result file of this build holds /study/outcomes: the page takes its table from there,
        # and those numbers must be the ones derived from each case's own tables.
        keys = ["flutter_onset", "flutter_onset_frequency", "flutter_onset_mach",
                "flutter_onset_at_start", "flutter_recovery", "divergence_onset",
                "divergence_onset_at_start", "divergence_recovery", "min_damping",
                "min_damping_velocity", "required_damping"]
        exe = os.environ.get("CCFLUTTER", str(ROOT / "build" / "ccflutter"))
        self.assertTrue(os.access(exe, os.X_OK), f"no ccflutter at {exe} (set CCFLUTTER)")
        compared = 0
        tmp = pathlib.Path(tempfile.mkdtemp())
        self.addCleanup(shutil.rmtree, tmp)
        for name in ("reg_fig06_cantilever_high_blowing", "reg_fig08_aircraft_high_blowing",
                     "reg_fig10_aircraft_sweep_at_cg", "reg_r09_static_stability"):
            path = tmp / f"{name}.h5"
            subprocess.run([exe, "run", str(ROOT / "tests" / "regression" / "studies" / f"{name}.yaml"),
                            "-q", "--no-cache", "-o", str(path)], check=True)
            data = explore.read_result(path)
            self.assertTrue(data["outcome_source"].startswith("/study/outcomes"), path.name)
            for c in data["cases"]:
                derived = explore.derive_outcomes(c["labels"], c["crossings"], c["min_damping"])
                for mode, o in derived["modes"].items():
                    table = c["outcomes"]["modes"][mode]
                    for k in keys:
                        self.assertEqual(table[k], o[k], f"{path.name} {c['id']} {mode} {k}")
                    compared += 1
                first, want = c["outcomes"]["first"], derived["first"]
                self.assertEqual(first is None, want is None, f"{path.name} {c['id']}")
                if want:
                    self.assertEqual(first["velocity"], want["velocity"])
                    self.assertEqual(first["kind"], want["kind"])
        self.assertGreater(compared, 30)


class Inputs(unittest.TestCase):
    def setUp(self):
        self.tmp = pathlib.Path(tempfile.mkdtemp())

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def test_missing_and_foreign_files_exit_2(self):
        rc, _, err = run([str(self.tmp / "nope.h5")])
        self.assertEqual(rc, 2)
        self.assertIn("no such file", err)
        junk = self.tmp / "junk.h5"
        junk.write_text("not hdf5")
        rc, _, err = run([str(junk)])
        self.assertEqual(rc, 2)
        self.assertIn("cannot open as HDF5", err)
        other = self.tmp / "other.h5"
        with h5py.File(other, "w") as f:
            f.attrs["schema"] = "something-else"
        rc, _, err = run([str(other)])
        self.assertEqual(rc, 2)
        self.assertIn("not a ccflutter result file", err)

    def test_missing_library_says_make_deps(self):
        rc, _, err = run([str(BASELINE), "-o", str(self.tmp / "p.html"), "--uplot",
                          str(self.tmp / "none")])
        self.assertEqual(rc, 2)
        self.assertIn("make deps", err)
        self.assertFalse((self.tmp / "p.html").exists())

    def test_page_is_self_contained_and_hostile_yaml_stays_data(self):
        hostile = self.tmp / "hostile.h5"
        shutil.copy(BASELINE, hostile)
        evil = "study: x\ndescription: </script><script>alert(1)</script> <!-- {{DATA}}\n"
        with h5py.File(hostile, "r+") as f:
            del f["provenance/study_yaml"]
            f["provenance/study_yaml"] = np.bytes_(evil)
        page = self.tmp / "hostile.html"
        rc, out, err = run([str(hostile), "-o", str(page)])
        self.assertEqual(rc, 0, err)
        text, data = page_data(page)
        self.assertEqual(data["study"]["study_yaml"], evil)
        self.assertEqual(text.count("<script"), 3)  # uPlot, the data, the page's code
        self.assertNotIn("{{", re.sub(r"<script.*?</script>", "", text, flags=re.S))
        self.assertIn("Content-Security-Policy", text)
        self.assertNotRegex(text, r"<(script|link|img)[^>]+(src|href)=")
        self.assertLess(page.stat().st_size, 5e6)

    def test_failed_case_has_a_row_and_no_curves(self):
        broken = self.tmp / "failed.h5"
        shutil.copy(BASELINE, broken)
        with h5py.File(broken, "r+") as f:
            g = f["cases"]["blown_sweep=45"]
            g.attrs["status"] = "failed"
            g.attrs["message"] = "eigen solver did not converge"
        data = explore.read_result(broken)
        failed = [c for c in data["cases"] if c["status"] == "failed"]
        self.assertEqual([c["id"] for c in failed], ["blown_sweep=45"])
        self.assertEqual(failed[0]["curves"], [])
        self.assertEqual(failed[0]["message"], "eigen solver did not converge")
        self.assertEqual(len(data["cases"]), 4)

    def test_index_links_pages_and_report(self):
        index = self.tmp / "index.html"
        rc, _, err = run(["--index", str(index), "--report", "REPORT.md", str(BASELINE)])
        self.assertEqual(rc, 0, err)
        text = index.read_text()
        self.assertIn('href="reg_r09_static_stability.html"', text)
        self.assertIn('href="REPORT.md"', text)


if __name__ == "__main__":
    unittest.main()

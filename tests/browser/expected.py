#!/usr/bin/python3
"""The truth the browser tests compare the explorer pages with, read from the HDF5 result files
directly with h5py (not through scripts/explore.py, so that a page whose embedded data or
drawing is wrong fails the test).

Usage: expected.py OUT.json RESULT.h5 [RESULT.h5 ...]
Writes {stem: {study, units, swept_keys, cases: [{id, status, labels, velocity,
damping{label: [...]}, frequency{label: [...]}, real{label: [bool]}, crossings: [...]}]}}."""

import json
import pathlib
import sys

import h5py
import numpy as np


def text(v):
    if isinstance(v, np.ndarray):
        v = v[()] if v.shape == () else v.tolist()[0]
    return v.decode() if isinstance(v, bytes) else str(v)


def floats(a):
    return [None if not np.isfinite(x) else float(x) for x in np.asarray(a, dtype=float)]


def swept_keys(study):
    keys = study.attrs.get("swept_keys")
    if keys is None or isinstance(keys, h5py.Empty):
        return []
    return [text(k) for k in np.atleast_1d(keys)]


def case_truth(g):
    c = {"id": text(g.attrs["id"]), "status": text(g.attrs["status"]),
         "labels": [text(x) for x in g["mode_label"][()]] if "mode_label" in g else []}
    if c["status"] == "failed" or "velocity" not in g:
        return c
    c["velocity"] = floats(g["velocity"][()])
    eig = g["eigenvalue"][()]
    eig = eig["r"] + 1j * eig["i"] if eig.dtype.names else eig
    c["damping"], c["frequency"], c["real"] = {}, {}, {}
    for j, m in enumerate(c["labels"]):
        c["damping"][m] = floats(g["damping"][:, j])
        c["frequency"][m] = floats(g["frequency"][:, j])
        c["real"][m] = [bool(x) for x in (eig[:, j].imag == 0.0)]
    if "sensitivities" in g:
        t = g["sensitivities"][()]
        ok = lambda r: "status" not in t.dtype.names or text(r["status"]) == "ok"
        c["sensitivities"] = [{"parameter": text(r["parameter"]), "normalised": float(r["normalised"]),
                               "outcome": "%s (%s)" % (text(r["quantity"]), text(r["mode"]))}
                              for r in t if ok(r) and np.isfinite(r["normalised"])]
    if "crossing_modes" in g:
        shapes = sorted(g["crossing_modes"].values(),
                        key=lambda s: int(s.attrs.get("crossing", 0)))
        c["mode_shapes"] = [{"station": floats(s["station"][()]),
                             "bending_amplitude": floats(s["bending_amplitude"][()]),
                             "twist_amplitude": floats(s["twist_amplitude"][()]),
                             "participation": {text(r["mode"]): float(r["participation"])
                                               for r in s["participation"][()]}
                             if "participation" in s else {}}
                            for s in shapes]
    c["required"] = {text(r["mode"]): float(r["required_structural_damping"])
                     for r in g["min_damping"][()]} if "min_damping" in g else {}
    c["crossings"] = [{"mode": text(r["mode"]), "kind": text(r["kind"]),
                       "velocity": float(r["velocity"]),
                       "at_sweep_start": bool(r["at_sweep_start"])}
                      for r in g["crossings"][()]] if "crossings" in g else []
    return c


def main():
    out, results = sys.argv[1], sys.argv[2:]
    truth = {}
    for path in results:
        with h5py.File(path, "r") as f:
            groups = sorted(f["cases"].values(), key=lambda g: int(g.attrs["index"]))
            truth[pathlib.Path(path).stem] = {
                "study": text(f.attrs["study_name"]),
                "swept_keys": swept_keys(f["study"]),
                "units": text(groups[0].attrs["units"]) if groups else "US",
                "cases": [case_truth(g) for g in groups]}
    pathlib.Path(out).write_text(json.dumps(truth))


if __name__ == "__main__":
    main()

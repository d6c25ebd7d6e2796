#!/usr/bin/python3
"""A test fixture for the explorer's hooks: a copy of a result file whose first case also holds
the datasets later schema versions add (docs/EXPLORER.md, "Hooks"): a `sensitivities` table and
one flutter mode shape under `crossing_modes/0` (replacing the case's real ones). The numbers are
made up for the test and say so (attribute `fixture`); the real shapes are tested on the real
pages.

Usage: make_hook_fixture.py IN.h5 OUT.h5"""

import shutil
import sys

import h5py
import numpy as np

FIXTURE = "test fixture for the explorer hooks (tests/browser/make_hook_fixture.py), not computed"


def main():
    src, out = sys.argv[1], sys.argv[2]
    shutil.copy(src, out)
    with h5py.File(out, "r+") as f:
        g = sorted(f["cases"].values(), key=lambda g: int(g.attrs["index"]))[0]
        # The last row is one the engine could not differentiate (status, NaN): no bar.
        rows = np.array([(b"wing.GJ", b"flutter_onset", b"1B", 1.2e-5, 0.35, b"ok"),
                         (b"fuselage.pitch_inertia", b"flutter_onset", b"1B", -2.0e-3, -0.8, b"ok"),
                         (b"wing.EI", b"required_damping", b"1B", 4.0e-9, 0.05, b"ok"),
                         (b"wing.sweep", b"flutter_onset", b"1B", np.nan, np.nan, b"sweep_end")],
                        dtype=[("parameter", "S32"), ("quantity", "S32"), ("mode", "S4"),
                               ("value", "f8"), ("normalised", "f8"), ("status", "S16")])
        d = g.create_dataset("sensitivities", data=rows)
        d.attrs["fixture"] = FIXTURE
        if "crossing_modes" in g:  # the real shapes of the run: replaced by the made-up one
            del g["crossing_modes"]
        shape = g.create_group("crossing_modes").create_group("0")
        shape.attrs.update({"mode": "1B", "kind": "flutter_onset", "velocity": 123.0,
                            "fixture": FIXTURE})
        station = np.linspace(0.0, 30.0, 7)
        for name, values, units in (
                ("station", station, "ft"),
                ("bending_amplitude", (station / 30.0) ** 2, "1"),
                ("bending_phase", np.zeros(7), "deg"),
                ("twist_amplitude", 0.3 * station / 30.0, "1"),
                ("twist_phase", np.full(7, 90.0), "deg")):
            shape.create_dataset(name, data=values).attrs["units"] = units


if __name__ == "__main__":
    main()

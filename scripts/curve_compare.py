#!/usr/bin/python3
"""Two or more tests of the same specimen, their curves against a reference's: the axial stress and
the crack count at 0.5, 0.8, 0.9 and 1.0 of the reference's peak strain (interpolated in each
test's records). A peak is one point of a path; the curve before it shows whether a loading is
quasi-static.
  scripts/curve_compare.py REF_TEST_DIR TEST_DIR...     (the folders of `gbmlab dem test`; needs python3-numpy)"""
import csv, sys
import numpy as np


def load(folder):
    rows = list(csv.DictReader(open(f"{folder}/stress_strain.csv")))
    column = lambda key: np.array([float(r[key]) for r in rows])
    return column("axial_strain"), column("axial_stress_MPa"), column("cracks")


e_ref, s_ref, c_ref = load(sys.argv[1])
peak_strain = e_ref[np.argmax(s_ref)]
for folder in sys.argv[2:]:
    e, s, c = load(folder)
    cells = []
    for share in (0.5, 0.8, 0.9, 1.0):
        x = share * peak_strain
        ds = np.interp(x, e, s) / np.interp(x, e_ref, s_ref) - 1
        dc = np.interp(x, e, c) / max(np.interp(x, e_ref, c_ref), 1) - 1
        cells.append(f"{share:.1f} x peak strain: stress {100 * ds:+.2f} %, cracks {100 * dc:+.1f} %")
    print(f"{folder}: " + "; ".join(cells))

"""A lab CSV (rockmass/lab_data.hpp's format) keyed as the DEM names its tests: tension (sigma_t,
positive), ucs, biaxial_<sigma3>MPa (sigma1 at that confinement) [MPa], and the UCS row's E [GPa]."""
import csv


def test_key(row):
    if row["test"] in ("tension", "ucs"):
        return row["test"]
    return f"biaxial_{float(row['sigma3_MPa']):g}MPa"


def read_lab(path):
    """(peaks by test, E_GPa of the ucs row or None)."""
    peaks, E_GPa = {}, None
    for r in csv.DictReader(l for l in open(path) if not l.startswith("#")):
        peaks[test_key(r)] = -float(r["sigma3_MPa"]) if r["test"] == "tension" else float(r["sigma1_MPa"])
        if r["test"] == "ucs" and r.get("E_GPa"):
            E_GPa = float(r["E_GPa"])
    return peaks, E_GPa

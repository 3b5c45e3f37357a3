"""The DEM points a dem-gbm diagnosis ran, against the lab: per model (null, each candidate, the
confirmation and refinement runs) and point, its material overrides, the mean over its seeds of
every row with its gap to the lab, and the RMS gap over sigma3 > 0.08 UCS with its shrink from the
material as given (the null's first point). What the surrogates were trained on, read directly.
  python3 scripts/dem_design_table.py RUNS LAB_CSV OUT_MD   (RUNS: a diagnosis' --out folder)"""
import glob, json, math, os, re, statistics, sys
from lab_csv import read_lab

runs, lab_csv, out_md = sys.argv[1], sys.argv[2], sys.argv[3]
lab, _ = read_lab(lab_csv)
sigma3 = lambda t: float(t[len("biaxial_"):-len("MPa")]) if t.startswith("biaxial_") else None


def point(folder):
    """Mean per test over the point's seeds, and its overrides beyond the material's."""
    values, material = {}, ""
    for f in glob.glob(f"{folder}/seed*/*/summary.json"):
        t = os.path.basename(os.path.dirname(f))
        if t not in lab:
            continue
        j = json.load(open(f))
        material = j["material"]
        values.setdefault(t, []).append(j["peak_strength_MPa"] if t == "tension" else j["sigma1_MPa"])
    overrides = re.sub(r"^[^\[]*\[|\]$", "", material).replace("smooth_joint.", "")
    return {t: statistics.mean(v) for t, v in values.items()}, re.sub(r"(\d\.\d{3})\d+", r"\1", overrides)


tests = sorted(lab, key=lambda t: -1 if t == "tension" else (sigma3(t) or 0))
confined = [t for t in tests if sigma3(t) is not None and sigma3(t) > 0.08 * lab["ucs"]]
points = [(os.path.basename(m), os.path.basename(e), *point(e))
          for m in sorted(glob.glob(f"{runs}/runs/*")) if os.path.isdir(f"{m}/evaluations")
          for e in sorted(glob.glob(f"{m}/evaluations/e*"))]
rms = lambda m: math.sqrt(statistics.mean((m[t] - lab[t]) ** 2 for t in confined)) if all(t in m for t in confined) else None
base = next((rms(m) for model, e, m, _ in points if model == "null" and e == "e000"), None)
run = [t for t in tests if any(t in m for _, _, m, _ in points)]
with open(out_md, "w") as fh:
    fh.write("| model | point | overrides | " + " | ".join(t.replace("biaxial_", "sigma1 at ").replace("MPa", " MPa") for t in run) +
             " | RMS gap, confined (MPa) | shrink |\n|---|---|---|" + "---:|" * (len(run) + 2) + "\n")
    fh.write("| lab | | | " + " | ".join(f"{lab[t]:.3g}" for t in run) + " | | |\n")
    for model, e, m, overrides in points:
        cell = lambda t: f"{m[t]:.3g} ({100 * (m[t] / lab[t] - 1):+.0f} %)" if t in m else ""
        g = rms(m)
        shrink = f"{100 * (1 - g / base):+.0f} %" if g is not None and base else ""
        fh.write(f"| {model} | {e} | `{overrides}` | " + " | ".join(cell(t) for t in run) +
                 f" | {'' if g is None else f'{g:.1f}'} | {shrink} |\n")
    fh.write(f"\nMeans over each point's seeds; confined: sigma3 > 0.08 x the lab UCS ({', '.join(f'{sigma3(t):g}' for t in confined)} MPa "
             "where run); the shrink is from the null's first point, the material as given.\n")

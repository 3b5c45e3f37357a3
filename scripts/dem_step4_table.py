"""The step-4 variants against the lab (scripts/dem_step4.sh): every test in rows.csv, and per variant
the mean over seeds of each row, its gap to the lab, the RMS gap over sigma3 > 0.08 UCS and the UCS
and sigma_t against the lab's in table.md. Variants with no runs in RUNS keep their rows.csv rows."""
import csv, json, math, os, statistics, sys
from lab_csv import read_lab

runs, lab_csv, report = sys.argv[1], sys.argv[2], sys.argv[3]
variants = {"base": "phi_b 35 deg (the calibrated base)", "friction75": "phi_b 75 deg (the paper's fix)",
            "friction75_cb3": "phi_b 75 deg, c_b 10.6 -> 3 MPa", "patton40": "Patton: phi_r 35 + i 40 deg",
            "bond75_mu35": "75 deg in the bonded strength only (sliding at tan 35 deg)",
            "slide75": "75 deg in the unbonded sliding only (bonded strength at 35 deg)",
            "f75_open50_g2um": "phi_b 75 deg, half the boundaries open by 2 um (no tension test)",
            # the opening set (scripts/dem_step4.sh opening)
            "dmg50": "half the boundaries unbonded (closed)", "dmg50_g2um": "half the boundaries open by 2 um",
            "dmg50_g8um": "half the boundaries open by 8 um",
            "dmg50_g2um_cb25": "half open by 2 um, c_b 10.6 -> 25 MPa", "dmg50_g2um_cb50": "half open by 2 um, c_b 10.6 -> 50 MPa",
            "f75": "phi_b 75 deg", "f55_dmg50_g2um": "phi_b 55 deg, half the boundaries open by 2 um",
            "f75_dmg50_g2um": "phi_b 75 deg, half the boundaries open by 2 um",
            "large": "large-strain joints (PFC's sj_large)", "f75_large": "phi_b 75 deg, large-strain joints",
            # the soft set (scripts/dem_step4.sh soft)
            "soft35": "soft boundaries (stiffness factor 0.015, c_b 13 MPa), phi_b 35 deg",
            "soft75": "soft boundaries, phi_b 75 deg", "soft75_cb3": "soft boundaries, phi_b 75 deg, c_b 3 MPa",
            "mid35": "boundaries between (stiffness factor 0.05), phi_b 35 deg", "mid75": "stiffness factor 0.05, phi_b 75 deg",
            "soft35_mu025": "soft boundaries, phi_b 35 deg, particle friction 0.07 -> 0.25",
            "soft75_mu025": "soft boundaries, phi_b 75 deg, particle friction 0.07 -> 0.25",
            "soft35_mu05": "soft boundaries, phi_b 35 deg, particle friction 0.07 -> 0.5",
            "soft75_mu05": "soft boundaries, phi_b 75 deg, particle friction 0.07 -> 0.5",
            # the dilation set (scripts/dem_step4.sh dilation)
            "psi10": "dilation psi 10 deg (sliding at tan 35 deg)", "psi20": "dilation psi 20 deg",
            "psi40": "dilation psi 40 deg", "dmg50_psi40": "dilation psi 40 deg, half the boundaries unbonded",
            "dmg80_psi40": "dilation psi 40 deg, 80 % of the boundaries unbonded",
            # the closure set (scripts/dem_step4.sh closure)
            **{f"f75_dmg{o}_g{g}um": f"phi_b 75 deg, {'half' if o == 50 else '80 %'} of the boundaries open by {g} um"
               for o in (50, 80) for g in ("0.25", "0.5", "1")},
            # at full size under the membrane, sigma_b raised to hold sigma_t (reports/dem_diagnosis/README.md)
            "f75_dmg50_g1um_sb64": "phi_b 75 deg, half of the boundaries open by 1 um, sigma_b 38 -> 64 kPa",
            "f75_dmg80_g1um_sb100": "phi_b 75 deg, 80 % of the boundaries open by 1 um, sigma_b 38 -> 100 kPa",
            "f75_dmg80_g1um_sb165": "phi_b 75 deg, 80 % of the boundaries open by 1 um, sigma_b 37 -> 165 kPa",
            "f75_dmg75_g1um_sb165": "phi_b 75 deg, 75 % of the boundaries open by 1 um, sigma_b 37 -> 165 kPa",
            "f75_dmg80_g1.5um_sb165": "phi_b 75 deg, 80 % of the boundaries open by 1.5 um, sigma_b 38 -> 165 kPa"}
lab, lab_E = read_lab(lab_csv)
tests = ["tension", "ucs", "biaxial_3.5MPa", "biaxial_10MPa", "biaxial_35MPa"]
sigma3 = {"tension": None, "ucs": 0.0, "biaxial_3.5MPa": 3.5, "biaxial_10MPa": 10.0, "biaxial_35MPa": 35.0}
rows = []
# A variant whose runs are not here (another machine made them) keeps its rows of the report's rows.csv.
kept = list(csv.DictReader(open(f"{report}/rows.csv"))) if os.path.exists(f"{report}/rows.csv") else []
# Another set without base runs takes the step4 set's base rows of the same size (the same material and seeds).
step4_rows = os.path.join(os.path.dirname(os.path.normpath(report)), "step4_" + os.path.normpath(report).rsplit("_", 1)[-1], "rows.csv")
if not os.path.isdir(f"{runs}/base") and not any(r["variant"] == "base" for r in kept) and os.path.exists(step4_rows):
    kept += [r for r in csv.DictReader(open(step4_rows)) if r["variant"] == "base"]
variants = {v: text for v, text in variants.items() if os.path.isdir(f"{runs}/{v}") or any(r["variant"] == v for r in kept)}
for v in variants:
    if not os.path.isdir(f"{runs}/{v}"):
        rows += [r for r in kept if r["variant"] == v]
        continue
    for seed in sorted(d for d in os.listdir(f"{runs}/{v}") if d.startswith("seed")):
        for t in tests:
            if not os.path.exists(f"{runs}/{v}/{seed}/{t}/summary.json"):
                continue  # a test the variant does not run
            j = json.load(open(f"{runs}/{v}/{seed}/{t}/summary.json"))
            value = j["peak_strength_MPa"] if t == "tension" else j["sigma1_MPa"]
            E = j["E_GPa"] if t == "ucs" else ""  # secant at 50 % of the peak
            rows.append(dict(variant=v, seed=seed[4:], test=t, value_MPa=value, lab_MPa=lab[t], E_GPa=E,
                             peak_confirmed=str(j["peak_confirmed"]).lower(), steps=j["steps"], wall_time_s=round(j["wall_time_s"], 1)))
means, modulus = {}, {}
for r in rows:
    means.setdefault(r["variant"], {}).setdefault(r["test"], []).append(float(r["value_MPa"]))
    if r.get("E_GPa") not in (None, ""):
        modulus.setdefault(r["variant"], []).append(float(r["E_GPa"]))
if "base" not in means:
    sys.exit(f"dem_step4_table.py: no base rows in {runs}/base, {report}/rows.csv or {step4_rows}: run the set with its base")
os.makedirs(report, exist_ok=True)
with open(f"{report}/rows.csv", "w", newline="") as fh:
    w = csv.DictWriter(fh, fieldnames=["variant", "seed", "test", "value_MPa", "lab_MPa", "E_GPa", "peak_confirmed", "steps",
                                       "wall_time_s"], restval="")
    w.writeheader()
    w.writerows(rows)
confined = [t for t in tests if sigma3[t] is not None and sigma3[t] > 0.08 * lab["ucs"]]
rms = lambda v: math.sqrt(statistics.mean((statistics.mean(means[v][t]) - lab[t]) ** 2 for t in confined))
with open(f"{report}/table.md", "w") as fh:
    fh.write("| variant | sigma_t (MPa) | UCS (MPa) | E (GPa) | " + " | ".join(f"sigma1 at {sigma3[t]:g} MPa" for t in confined) +
             " | RMS gap, sigma3 > 0.08 UCS (MPa) | gap shrink |\n")
    fh.write("|---|---:|---:|---:|" + "---:|" * len(confined) + "---:|---:|\n")
    fh.write(f"| lab | {lab['tension']:.3f} | {lab['ucs']:.1f} | {lab_E:.1f} | " + " | ".join(f"{lab[t]:.1f}" for t in confined) +
             " | | |\n")
    for v, text in variants.items():
        m = {t: statistics.mean(means[v][t]) for t in tests if t in means[v]}
        cell = lambda t, d: f"{m[t]:.{d}f} ({100 * (m[t] / lab[t] - 1):+.0f} %)" if t in m else "not run"
        E = f"{statistics.mean(modulus[v]):.1f}" if v in modulus else "not read"
        fh.write(f"| {text} | {cell('tension', 3)} | {cell('ucs', 1)} | {E} | " + " | ".join(cell(t, 1) for t in confined) +
                 f" | {rms(v):.1f} | {100 * (1 - rms(v) / rms('base')):+.0f} % |\n")
    counts = sorted({len(means[v]["ucs"]) for v in variants if "ucs" in means[v]})
    fh.write(f"\nMeans over {'-'.join(map(str, (counts[0], counts[-1]) if len(counts) > 1 else counts))} seeds; every test in rows.csv. E: the UCS tests' secant at 50 % of the "
             "peak (rows run before this column: not read).\n")

"""The capped adaptive loading (cracking_cap_check.sh) against the fixed 0.0125 m/s and the uncapped
adaptive peaks of reports/adaptive_loading/comparison.csv, the same specimens: per test, then per
material and test over the seeds (mean paired difference and its standard error)."""
import csv, json, statistics, sys

out, report = sys.argv[1], sys.argv[2]
rows = []
for r in csv.DictReader(open(f"{report}/comparison.csv")):
    c = json.load(open(f"{out}/{r['material']}_capped/{r['seed']}/{r['test']}/summary.json"))
    fixed = float(r["peak_fixed_MPa"])
    cracks_fixed = int(r["cracks_fixed"])
    rows.append(dict(material=r["material"], seed=r["seed"], test=r["test"], peak_fixed_MPa=fixed,
                     peak_adaptive_MPa=float(r["peak_adaptive_MPa"]), peak_capped_MPa=c["peak_strength_MPa"],
                     adaptive_diff=float(r["peak_diff"]), capped_diff=c["peak_strength_MPa"] / fixed - 1,
                     capped_E_diff=c["E_GPa"] / float(r["E_fixed_GPa"]) - 1,
                     capped_cracks_diff=c["cracks_at_peak"]["total"] / cracks_fixed - 1 if cracks_fixed else float("nan"),
                     steps_fixed=int(r["steps_fixed"]), steps_adaptive=int(r["steps_adaptive"]), steps_capped=c["steps"]))
with open(f"{report}/cracking_cap.csv", "w", newline="") as fh:
    w = csv.DictWriter(fh, fieldnames=list(rows[0]))
    w.writeheader()
    w.writerows(rows)

def paired(values):
    m = statistics.mean(values)
    se = statistics.stdev(values) / len(values) ** 0.5 if len(values) > 1 else float("nan")
    return f"{100 * m:+.2f} ± {100 * se:.2f} %"

with open(f"{report}/cracking_cap.md", "w") as fh:
    fh.write("# The cracking cap (--cracking-factor 2) against the fixed 0.0125 m/s and the uncapped adaptive loading\n\n"
             "10 x 25 mm, the specimens of `comparison.md`; peaks against the fixed rate's.\n\n"
             "| material | seed | test | peak fixed (MPa) | adaptive | capped | capped E | capped cracks at peak | "
             "steps fixed | adaptive | capped |\n|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n")
    for r in rows:
        fh.write(f"| {r['material']} | {r['seed']} | {r['test']} | {r['peak_fixed_MPa']:.2f} | {100*r['adaptive_diff']:+.2f} % | "
                 f"{100*r['capped_diff']:+.2f} % | {100*r['capped_E_diff']:+.2f} % | {100*r['capped_cracks_diff']:+.1f} % | "
                 f"{r['steps_fixed']} | {r['steps_adaptive']} | {r['steps_capped']} |\n")
    fh.write("\nOver the seeds: the mean paired difference from the fixed rate ± its standard error; the last row "
             "of each material pools its three compression tests (9 pairs).\n\n"
             "| material | test | adaptive | capped | steps adaptive | steps capped |\n|---|---|---:|---:|---:|---:|\n")
    for material in ("intact", "granulated"):
        mine = [r for r in rows if r["material"] == material]
        groups = [(t, [r for r in mine if r["test"] == t]) for t in sorted({r["test"] for r in mine})]
        groups.append(("UCS + biaxial", [r for r in mine if r["test"] != "tension"]))
        for test, g in groups:
            fh.write(f"| {material} | {test} | {paired([r['adaptive_diff'] for r in g])} | {paired([r['capped_diff'] for r in g])} | "
                     f"{sum(r['steps_adaptive'] for r in g)} | {sum(r['steps_capped'] for r in g)} |\n")
print(open(f"{report}/cracking_cap.md").read())

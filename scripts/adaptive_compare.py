"""Per test and seed: adaptive against fixed (peak, E, cracks at peak, steps), then per test over the
seeds: the mean difference against its paired standard error. Used by adaptive_check.sh."""
import csv, json, os, statistics, sys

out, size, report = sys.argv[1], sys.argv[2], sys.argv[3]
rows = []
for material in ("intact", "granulated"):
    fixed_root, adaptive_root = f"{out}/{material}_fixed", f"{out}/{material}_adaptive"
    for seed in sorted(d for d in os.listdir(fixed_root) if d.startswith("seed")):
        for test in sorted(os.listdir(f"{fixed_root}/{seed}")):
            if test == "specimen":
                continue
            f = json.load(open(f"{fixed_root}/{seed}/{test}/summary.json"))
            a = json.load(open(f"{adaptive_root}/{seed}/{test}/summary.json"))
            rel = lambda k: a[k] / f[k] - 1 if f[k] else float("nan")
            cf, ca = f["cracks_at_peak"]["total"], a["cracks_at_peak"]["total"]
            rows.append(dict(material=material, seed=seed, test=test,
                             peak_fixed_MPa=f["peak_strength_MPa"], peak_adaptive_MPa=a["peak_strength_MPa"],
                             peak_diff=rel("peak_strength_MPa"), E_fixed_GPa=f["E_GPa"], E_adaptive_GPa=a["E_GPa"],
                             E_diff=rel("E_GPa"), cracks_fixed=cf, cracks_adaptive=ca,
                             cracks_diff=ca / cf - 1 if cf else float("nan"),
                             steps_fixed=f["steps"], steps_adaptive=a["steps"], speedup=f["steps"] / a["steps"],
                             wall_fixed_s=f["wall_time_s"], wall_adaptive_s=a["wall_time_s"]))
os.makedirs(report, exist_ok=True)
with open(f"{report}/comparison.csv", "w", newline="") as fh:
    w = csv.DictWriter(fh, fieldnames=list(rows[0]))
    w.writeheader()
    w.writerows(rows)
with open(f"{report}/comparison.md", "w") as fh:
    fh.write(f"# Adaptive loading against the slow fixed rate ({size} mm, 0.0125 m/s reference)\n\n")
    fh.write("| material | seed | test | peak fixed (MPa) | peak adaptive | diff | E diff | cracks at peak diff | steps fixed | steps adaptive | fewer steps |\n")
    fh.write("|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n")
    for r in rows:
        fh.write(f"| {r['material']} | {r['seed']} | {r['test']} | {r['peak_fixed_MPa']:.2f} | {r['peak_adaptive_MPa']:.2f} | "
                 f"{100*r['peak_diff']:+.2f} % | {100*r['E_diff']:+.2f} % | {100*r['cracks_diff']:+.1f} % | "
                 f"{r['steps_fixed']} | {r['steps_adaptive']} | {r['speedup']:.2f}x |\n")
    fh.write("\nOver the seeds (what a suite reports): mean peak of each loading, and the mean of the paired "
             "differences with its standard error (a |t| below 2: no difference the seeds can show).\n\n")
    fh.write("| material | test | seeds | fixed mean ± sd (MPa) | adaptive mean ± sd | mean diff ± se | t |\n")
    fh.write("|---|---|---:|---:|---:|---:|---:|\n")
    for material in ("intact", "granulated"):
        for test in sorted({r["test"] for r in rows if r["material"] == material}):
            group = [r for r in rows if r["material"] == material and r["test"] == test]
            f = [r["peak_fixed_MPa"] for r in group]
            a = [r["peak_adaptive_MPa"] for r in group]
            d = [100 * r["peak_diff"] for r in group]
            sd = lambda x: statistics.stdev(x) if len(x) > 1 else float("nan")
            se = sd(d) / len(d) ** 0.5
            t = statistics.mean(d) / se if se > 0 else float("nan")
            fh.write(f"| {material} | {test} | {len(group)} | {statistics.mean(f):.2f} ± {sd(f):.2f} | "
                     f"{statistics.mean(a):.2f} ± {sd(a):.2f} | {statistics.mean(d):+.2f} ± {se:.2f} % | {t:+.1f} |\n")
    worst = lambda k: max(abs(r[k]) for r in rows)
    fh.write(f"\nWorst |peak diff| {100*worst('peak_diff'):.2f} %, |E diff| {100*worst('E_diff'):.2f} %, "
             f"|cracks diff| {100*worst('cracks_diff'):.1f} %; steps {sum(r['steps_fixed'] for r in rows)} fixed, "
             f"{sum(r['steps_adaptive'] for r in rows)} adaptive; wall time {sum(r['wall_fixed_s'] for r in rows):.0f} s fixed, "
             f"{sum(r['wall_adaptive_s'] for r in rows):.0f} s adaptive (as run, machine shared).\n")
print(open(f"{report}/comparison.md").read())

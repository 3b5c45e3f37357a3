#!/usr/bin/env python3
"""Table 3 runs under other loadings against a reference run of the same specimens.

  scripts/loading_compare.py REF_NAME=RUNS_DIR NAME=RUNS_DIR [NAME=RUNS_DIR ...] > comparison.md

Each RUNS_DIR is a `scripts/table3.sh` runs folder (intact/, granulated/, granulated_confined/,
each with seedN/TEST/summary.json). Per test kind (tension, UCS, biaxial at each confinement:
its strength, E and cracks at the peak) it prints every loading's mean +- sd over seeds, each loading's paired difference
from the reference (mean +- standard error over seeds, and each seed's), that difference in the
reference's seed sd, and the test-steps. Only tests that every run has finished are compared, so
a partial reference compares what it has.
"""
import json
import statistics as st
import sys
from pathlib import Path

GROUPS = [("intact", "intact"), ("granulated", "granulated"), ("granulated_confined", "granulated")]


def tests(root):
    """{(material, test, quantity): {seed: (value, steps)}} of every finished test under root."""
    out = {}
    for group, material in GROUPS:
        for summary in sorted(Path(root, group).glob("seed*/*/summary.json")):
            test, seed = summary.parent.name, int(summary.parent.parent.name[4:])
            if test == "specimen":
                continue
            j = json.loads(summary.read_text())
            strength = {"tension": ("sigma_t_MPa", -j["sigma3_MPa"]), "ucs": ("UCS_MPa", j["sigma1_MPa"])}
            name, value = strength.get(test, ("sigma1_MPa", j["sigma1_MPa"]))
            values = {name: value, "E_GPa": j["E_GPa"], "cracks at the peak": j["cracks_at_peak"]["total"]}
            for quantity, v in values.items():
                out.setdefault((material, test, quantity), {})[seed] = (v, j["steps"])
    return out


def order(key):
    material, test, quantity = key
    rank = {"tension": -2, "ucs": -1}.get(test)
    return (material != "intact", rank if rank is not None else float(test[8:-3]), quantity[0] in "Ec", quantity)


def spread(values):
    mean = st.mean(values)
    return mean, (st.stdev(values) if len(values) > 1 else 0.0)


def main(args):
    if len(args) < 2 or any("=" not in a for a in args):
        sys.exit(__doc__)
    runs = [(a.split("=", 1)[0], tests(a.split("=", 1)[1])) for a in args]
    (ref_name, ref), others = runs[0], runs[1:]
    head = [f"{ref_name}, mean ± sd"] + [f"{n}, mean ± sd" for n, _ in others]
    head += [f"{n} − {ref_name}, paired (per seed)" for n, _ in others] + [f"{n}, in {ref_name}'s sd" for n, _ in others]
    print("| material | test | quantity | seeds | " + " | ".join(head) + " |")
    print("|" + "---|" * 4 + "---:|" * len(head))
    steps = {n: 0 for n, _ in runs}
    for key in sorted(ref, key=order):
        seeds = sorted(set(ref[key]).intersection(*(set(o.get(key, {})) for _, o in others)))
        if not seeds:
            continue
        cells, diffs, in_sd = [], [], []
        r_mean, r_sd = spread([ref[key][s][0] for s in seeds])
        for name, run in runs:
            mean, sd = spread([run[key][s][0] for s in seeds])
            cells.append(f"{mean:.4g} ± {sd:.2g}" if len(seeds) > 1 else f"{mean:.4g}")
            if key[2].endswith("MPa"):
                steps[name] += sum(run[key][s][1] for s in seeds)
            if run is ref:
                continue
            d = [100 * (run[key][s][0] / ref[key][s][0] - 1) for s in seeds]
            per_seed = ", ".join(f"{x:+.1f}" for x in d)
            if len(d) > 1:
                diffs.append(f"{st.mean(d):+.1f} ± {st.stdev(d) / len(d) ** 0.5:.1f} % ({per_seed})")
            else:
                diffs.append(f"{d[0]:+.1f} %")
            in_sd.append(f"{(mean - r_mean) / r_sd:+.2f}" if r_sd > 0 else "")
        material, test, quantity = key
        print(f"| {material} | {test} | {quantity} | {len(seeds)} | " + " | ".join(cells + diffs + in_sd) + " |")
    print()
    print("Test-steps over the compared tests: " + ", ".join(f"{n} {s / 1e6:.2f} M" for n, s in steps.items()) + ".")


if __name__ == "__main__":
    main(sys.argv[1:])

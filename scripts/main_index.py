"""The main job's index: every figure and table of scripts/run.sh, the lab data beside the
simulation. Usage: main_index.py OUT LABEL SECONDS (called by scripts/run.sh)."""
import json
import os
import sys

out, label, seconds = sys.argv[1], sys.argv[2], int(sys.argv[3])
rel = lambda path: os.path.relpath(path, out)


def load(path):
    with open(path) as f:
        return json.load(f)


def section4(summary):
    fit = summary["intact_fit"]["parameters"]
    conf = summary["confined"]
    return {
        "sigma_ci_MPa": fit["sigma_ci_MPa"]["value"],
        "m_i": fit["m_i"]["value"],
        "ucs_ratio": summary["ucs_ratio"],
        "gsi_eq": summary["gsi_eq"]["gsi"] if summary["gsi_eq"] else float("nan"),
        "ratio": conf["mean_ratio_to_intact"],
        "gsi_app": conf["apparent_gsi"]["fit"]["parameters"]["gsi"]["value"],
        "gsi_app_err": conf["apparent_gsi"]["fit"]["parameters"]["gsi"]["std_err"],
    }


lab = section4(load("reports/marble/summary.json"))
sim = section4(load(f"{out}/figure12/summary.json"))
lab_d = load("reports/marble/diagnosis/diagnosis.json")
sim_d = load(f"{out}/diagnosis/diagnosis.json")
hb = load(f"{out}/hb_fit_intact.json")
with open(f"{out}/table3/table3.md") as f:
    table3 = f.read().split("\n", 1)[1].strip()

lines = [
    f"# The main job: lab data and virtual lab, {label}",
    "",
    f"Made by `scripts/run.sh{' --full' if 'full' in label else ''}` in {seconds} s after the build. "
    "The lab data are the shipped Wombeyan marble (`data/lab/`); the simulation is the virtual lab with "
    "Bahrani et al.'s Table 1-2 micro-properties (`data/dem/marble_*.toml`), adaptive loading. "
    "Every number here is in the files named beside it.",
    "",
    "## The paper's Figure 12, lab and simulation side by side",
    "",
    "| lab data (`reports/marble/`) | simulation (`figure12/`) |",
    "|---|---|",
    f"| ![lab]({rel('reports/marble/figure12.png')}) | ![simulation](figure12/figure12.png) |",
    "",
    "| quantity | lab | simulation |",
    "|---|---:|---:|",
    f"| intact sigma_ci (MPa), m_i | {lab['sigma_ci_MPa']:.1f}, {lab['m_i']:.2f} | {sim['sigma_ci_MPa']:.1f}, {sim['m_i']:.2f} |",
    f"| damaged UCS / sigma_ci | {lab['ucs_ratio']:.3f} | {sim['ucs_ratio']:.3f} |",
    f"| GSI_eq (unconfined) | {lab['gsi_eq']:.1f} | {sim['gsi_eq']:.1f} |",
    f"| confined strength / intact | {lab['ratio']:.3f} | {sim['ratio']:.3f} |",
    f"| apparent GSI, confined fit | {lab['gsi_app']:.1f} ± {lab['gsi_app_err']:.1f} | {sim['gsi_app']:.1f} ± {sim['gsi_app_err']:.1f} |",
    "",
    "## Table 3: the virtual lab against the paper's GBM and the lab (`table3/`)",
    "",
    table3,
    "",
    "![envelopes](table3/envelopes.png)",
    "",
    f"Hoek-Brown fit of the simulated intact envelope (`hb_fit_intact.json`): sigma_ci "
    f"{hb['sigma_ci_MPa']['value']:.1f} ± {hb['sigma_ci_MPa']['std_err']:.1f} MPa, m_i "
    f"{hb['m_i']['value']:.2f} ± {hb['m_i']['std_err']:.2f}.",
    "",
    "## Where the Hoek-Brown/GSI model misses: the diagnosis of both pairs",
    "",
    "| data | effects added, in order | confined-range gap before -> after (MPa RMS) |",
    "|---|---|---|",
    f"| lab (`reports/marble/diagnosis/`) | {', '.join(lab_d['effects_added']) or 'none'} | "
    f"{lab_d['confined']['gap_before_MPa']:.1f} -> {lab_d['confined']['gap_after_MPa']:.1f} |",
    f"| simulation (`diagnosis/`) | {', '.join(sim_d['effects_added']) or 'none'} | "
    f"{sim_d['confined']['gap_before_MPa']:.1f} -> {sim_d['confined']['gap_after_MPa']:.1f} |",
    "",
    "| lab | simulation |",
    "|---|---|",
    f"| ![lab diagnosis]({rel('reports/marble/diagnosis/diagnosis.png')}) | ![simulation diagnosis](diagnosis/diagnosis.png) |",
    "",
    "## Files",
    "",
    "- `triaxial_intact.csv`, `triaxial_granulated.csv`: the simulated envelopes in the lab format (`gbmlab hb fit` reads them)",
    "- `table3/`: `table3.csv|md`, `envelopes.csv|png`, crack pictures",
    "- `figure12/`: the Section-4 analysis of the simulated pair (`summary.md`, `figure12_points.csv`, `summary.json`)",
    "- `diagnosis/`: `diagnosis.md`, `diagnosis.json`, `disagreement.csv`, `diagnosis.png`",
    "- the runs themselves (per test: stress-strain, cracks, VTK, summaries) stay in `runs/` (not committed)",
    "",
]
with open(f"{out}/README.md", "w") as f:
    f.write("\n".join(lines))

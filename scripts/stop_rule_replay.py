#!/usr/bin/env python3
"""Replays the post-peak stop rule on the records of finished virtual tests.

A stop rule does not change the dynamics, only where a test ends: the records of a test run under
the newer, later stop hold the whole trajectory an earlier stop would have ended on. This replays
dem/lab/lab.cpp's rule on them twice - with the strain share of the peak strain set to 0 (the rule
before) and to the share the test ran with - and prints, per test, the peak, its strain, the secant
E at half the peak and the steps under each.

usage: scripts/stop_rule_replay.py SUITE_OR_TEST_FOLDER... > table.csv
"""
import csv
import json
import pathlib
import sys

STOP_FRACTION = {"tension": 0.5, "ucs": 0.8, "biaxial": 0.9}
POST_PEAK_DROP, STOP_RECORDS = 0.98, 5


def replay(rows, test, share, strain_limit):
    """The peak [MPa], its strain, the secant E at half the peak [GPa] and the last step, as lab.cpp."""
    column = "deviator_MPa" if test == "biaxial" else "axial_stress_MPa"
    strength = (lambda r: -r[column]) if test == "tension" else (lambda r: r[column])
    peak, peak_strain, cracks_at_peak, past, below, end = 0.0, 0.0, 0, False, 0, len(rows) - 1
    for k, r in enumerate(rows[1:], start=1):  # the first record is the start of the loading
        s = strength(r)
        if s > peak:
            peak, peak_strain, cracks_at_peak, past = s, r["axial_strain"], r["cracks"], False
        elif peak > 0 and s < POST_PEAK_DROP * peak and cracks_at_peak > 0:
            past = True
        below = below + 1 if past and s < STOP_FRACTION[test] * peak else 0
        if below >= STOP_RECORDS and abs(r["axial_strain"]) >= (1 + share) * abs(peak_strain):
            end = k
            break
        if abs(r["axial_strain"]) >= strain_limit:
            end = k
            break
    E = float("nan")
    for a, c in zip(rows[:end], rows[1:end + 1]):
        sa, sc = strength(a), strength(c)
        if sa < 0.5 * peak <= sc:
            f = (0.5 * peak - sa) / (sc - sa)
            E = abs(0.5 * peak / (a["axial_strain"] + f * (c["axial_strain"] - a["axial_strain"]))) / 1e3
            break
    return peak, peak_strain, E, int(rows[end]["step"])


def main(folders):
    out = csv.writer(sys.stdout, lineterminator="\n")
    out.writerow(["suite", "test", "sigma3_MPa", "seed", "stop_strain_share", "peak_before_MPa", "peak_MPa",
                  "peak_change_pct", "E_before_GPa", "E_GPa", "peak_strain_before", "peak_strain",
                  "loading_steps_before", "loading_steps", "extra_steps_pct_of_test", "stop_reason"])
    for folder in map(pathlib.Path, folders):
        summaries = [folder / "summary.json"] if (folder / "summary.json").exists() else \
            sorted(p for p in folder.glob("seed*/*/summary.json") if (p.parent / "stress_strain.csv").exists())
        for summary in summaries:
            s = json.loads(summary.read_text())
            with open(summary.parent / "stress_strain.csv") as f:
                rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
            share = s.get("stop_strain_share", 0.0)
            strain_limit = abs(rows[-1]["axial_strain"]) if s["stop_reason"] == "strain limit" else 1.0
            before = replay(rows, s["test"], 0.0, strain_limit)
            now = replay(rows, s["test"], share, strain_limit)
            # The replay of the rule the test ran with must land where the test stopped.
            assert now[3] == int(rows[-1]["step"]) and abs(now[0] / s["peak_strength_MPa"] - 1) < 1e-12, summary
            test_steps_before = s["steps"] - (now[3] - before[3])
            out.writerow([folder.name, s["test"], f"{s['sigma3_MPa']:.4g}", s["seed"], share, f"{before[0]:.6g}",
                          f"{now[0]:.6g}", f"{100 * (now[0] / before[0] - 1):.3g}", f"{before[2]:.5g}",
                          f"{now[2]:.5g}", f"{before[1]:.4g}", f"{now[1]:.4g}", before[3], now[3],
                          f"{100 * (now[3] - before[3]) / test_steps_before:.3g}", s["stop_reason"]])


if __name__ == "__main__":
    main(sys.argv[1:])

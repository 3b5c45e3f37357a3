#!/usr/bin/env python3
"""Wall time of every virtual test under the given suite folders, as Markdown.

  scripts/lab_timing.py PHASES.tsv SUITE_DIR...  > timing.md

PHASES.tsv: one line per phase of the calling script, "name<TAB>seconds[<TAB>start]" (each suite's
wall time, genesis included; start in seconds from the script's). With starts, phases may overlap
and the total is the span from the first start to the last end; without, they ran one after the
other and the total is their sum. Each test's row comes from its summary.json (steps, wall_time_s, stop_reason).
"""
import json
import pathlib
import sys


def main():
    phases = [line.rstrip("\n").split("\t") for line in open(sys.argv[1]) if line.strip()]
    rows = []
    for root in sys.argv[2:]:
        for f in sorted(pathlib.Path(root).glob("seed*/*/summary.json")):
            s = json.loads(f.read_text())
            if "steps" not in s:  # the specimen's summary
                continue
            rows.append((f"{pathlib.Path(root).name}/{f.parent.parent.name}/{f.parent.name}", s["steps"],
                         s["wall_time_s"], s.get("peak_strength_MPa"), s.get("stop_reason", "")))
    if all(len(p) == 3 for p in phases):
        start = min(float(p[2]) for p in phases)
        total = max(float(p[2]) + float(p[1]) for p in phases) - start
        print("| phase | from s | to s | wall s |\n|---|---:|---:|---:|")
        for name, sec, t0 in phases:
            t0 = float(t0) - start
            print(f"| {name} | {t0:.0f} | {t0 + float(sec):.0f} | {float(sec):.0f} |")
        print(f"| **total** (first start to last end) | | | **{total:.0f}** ({total / 60:.1f} min) |\n")
    else:
        total = sum(float(p[1]) for p in phases)
        print("| phase | wall s |\n|---|---:|")
        for name, sec in phases:
            print(f"| {name} | {float(sec):.0f} |")
        print(f"| **total** | **{total:.0f}** ({total / 60:.1f} min) |\n")
    print("| test | steps | wall s | peak MPa | ended by |\n|---|---:|---:|---:|---|")
    for name, steps, wall, peak, why in rows:
        print(f"| {name} | {steps} | {wall:.0f} | {'' if peak is None else f'{peak:.4g}'} | {why} |")
    walls = sorted(r[2] for r in rows)
    if walls:
        print(f"\n{len(walls)} tests (a test copied from another suite is listed in both); wall time per test "
              f"{walls[0]:.0f}-{walls[-1]:.0f} s, median {walls[len(walls) // 2]:.0f} s, "
              f"{sum(w > 180 for w in walls)} over 3 min.")


if __name__ == "__main__":
    main()

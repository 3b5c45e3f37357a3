#!/usr/bin/env python3
"""Wall time of every virtual test under the given suite folders, as Markdown.

  scripts/lab_timing.py PHASES.tsv SUITE_DIR...  > timing.md

PHASES.tsv: one line per phase of the calling script, "name<TAB>seconds[<TAB>start]" (each suite's
wall time, genesis included; start in seconds from the script's; without one, a phase began where
the one before it ended). Phases may overlap: the total is the span from the first start to the
last end. Each test's row comes from its summary.json (steps, wall_time_s, stop_reason).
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
    spans, end = [], 0.0  # (name, from, to); a phase with no start began where the one before ended
    for p in phases:
        t0 = float(p[2]) if len(p) == 3 else end
        end = t0 + float(p[1])
        spans.append((p[0], t0, end))
    start = min((t0 for _, t0, _ in spans), default=0.0)
    total = max((t1 for _, _, t1 in spans), default=start) - start
    print("| phase | from s | to s | wall s |\n|---|---:|---:|---:|")
    for name, t0, t1 in spans:
        print(f"| {name} | {t0 - start:.0f} | {t1 - start:.0f} | {t1 - t0:.0f} |")
    print(f"| **total** (first start to last end) | | | **{total:.0f}** ({total / 60:.1f} min) |\n")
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

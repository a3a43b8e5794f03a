"""The lost episodes of a step probe's run (results/2026-12-29-s41/flip/flip_probe.py: `legmanip eval` with every
step and walk logged as a STEP or WALK JSON line on stderr), step by step: leg, rotation error to the goal (deg), tilt
(deg), flow (cm), the object's base-frame xy (m), the push (m); and the walks. Then every logged step's flow change by
the object's distance from the base. (Session 43's results/2026-12-29-s41/flip42/failures.py, for any probe's files.)

    python tools/probe_failures.py PROBE.log PROBE.json > failures.txt
"""

from __future__ import annotations

import argparse
import json
from collections import defaultdict
from pathlib import Path


def probe_episodes(log_lines: list[str]) -> list[list[tuple[str, dict]]]:
    """Returns the probe log's records, (kind, record) with kind STEP or WALK, split into episodes (each starts at a
    step 1); other lines are skipped."""
    episodes, current = [], []
    for line in log_lines:
        kind, _, body = line.partition(" ")
        if kind not in ("STEP", "WALK"):
            continue
        record = json.loads(body)
        if kind == "STEP" and record["step"] == 1 and current:
            episodes.append(current)
            current = []
        current.append((kind, record))
    if current:
        episodes.append(current)
    return episodes


def failure_lines(episodes: list[list[tuple[str, dict]]], outcomes: list[dict]) -> list[str]:
    """Returns the printout: each lost episode's steps and walks, then the flow change by the object's distance.
    ValueError where the log and the eval JSON hold different numbers of episodes."""
    if len(episodes) != len(outcomes):
        raise ValueError(f"the probe log holds {len(episodes)} episodes, its eval JSON {len(outcomes)}")
    lines = []
    for i, (trace, outcome) in enumerate(zip(episodes, outcomes, strict=True)):
        if outcome["success"]:
            continue
        lines.append(f"episode {i}: {outcome['object']}, final flow {100 * outcome['final_flow_m']:.1f} cm, "
                     f"walks {outcome['walks']}")
        for kind, r in trace:
            b = r["before"]
            if kind == "WALK":
                lines.append(f"  walk after step {r['steps_so_far']}: object {b['object_base'][:2]} -> "
                             f"{r['after']['object_base'][:2]}")
                continue
            a = r["after"]
            lines.append(f"  step {r['step']} {r['leg']}: error {b['goal_error_deg']} -> {a['goal_error_deg']}, tilt "
                         f"{b['tilt_deg']} -> {a['tilt_deg']}, flow {b['flow_cm']} -> {a['flow_cm']}, object "
                         f"{b['object_base'][:2]} -> {a['object_base'][:2]}, push {r['push']}")
    by_distance = defaultdict(list)
    for trace in episodes:
        for kind, r in trace:
            if kind == "STEP":
                x, y = r["before"]["object_base"][:2]
                bin_cm = int(100 * (x * x + y * y) ** 0.5) // 4 * 4
                by_distance[bin_cm].append(r["after"]["flow_cm"] - r["before"]["flow_cm"])
    lines.append("flow change by the object's distance from the base:")
    for cm, changes in sorted(by_distance.items()):
        lines.append(f"  {cm}-{cm + 4} cm: {len(changes)} steps, mean {sum(changes) / len(changes):+.2f} cm, "
                     f"{sum(c > 0 for c in changes)} worse, {sum(abs(c) < 0.3 for c in changes)} moved the flow < 3 mm")
    return lines


def main(argv: list[str] | None = None) -> int:
    """Prints the lost episodes of one probe run."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("log", type=Path, help="the probe's stderr (STEP and WALK lines)")
    parser.add_argument("result", type=Path, help="the probe's eval JSON (--out)")
    args = parser.parse_args(argv)
    outcomes = json.loads(args.result.read_text())["per_episode"]
    print("\n".join(failure_lines(probe_episodes(args.log.read_text().splitlines()), outcomes)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

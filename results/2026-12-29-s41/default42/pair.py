"""Pairs each legmanip 0.1.42 default run (evals/d42_*, walks facing the goal) with the same cell under 0.1.41 (walks
keeping the heading; session 40's files, and for the PyBullet baselines ../pybullet/evals/) on the same episodes:
wins, episodes each side wins alone, McNemar's p, walks, falls, mean final flow. Missing runs are skipped.

    python results/2026-12-29-s41/default42/pair.py
"""
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[2] / "tools"))
from summarise_screens import load, mcnemar_p, paired  # noqa: E402

S40 = HERE.parents[1] / "2026-12-28-s40" / "approach"
CELLS = {
    "box-flip-push__ours__mujoco": S40 / "evals" / "wr_box-flip-push_ours_seed0.json",
    "multi-push-random__ours__mujoco": S40 / "evals" / "wr_multi-push-random_ours_seed0.json",
    "multi-push-fixed__ours__mujoco": S40 / "evals" / "wr_multi-push-fixed_ours_seed0.json",
    "box-push-random__ours__mujoco": S40 / "evals" / "wr_box-push-random_ours_seed0.json",
    "box-push-fixed__ours__mujoco": S40 / "items" / "wr_box-push-fixed__ours__mujoco.json",
    "box-push-random__planning__mujoco": S40 / "evals" / "wr_box-push-random_planning_seed0.json",
    "box-push-random__flow__mujoco": S40 / "items" / "wr_box-push-random__flow__mujoco.json",
    "box-push-random__random-location__mujoco": S40 / "items" / "wr_box-push-random__random-location__mujoco.json",
    "box-push-random__ours__right": S40 / "items" / "wr_box-push-random__ours__right.json",
    "box-push-random__ours-left-leg__right": S40 / "items" / "wr_box-push-random__ours-left-leg__right.json",
    "box-push-random__ours__pybullet": S40 / "evals" / "wr_box-push-random_ours_pybullet_seed0.json",
    **{f"{task}__ours__pybullet": HERE.parent / "pybullet" / "evals" / f"wr_{task}__ours__pybullet.json"
       for task in ("multi-push-fixed", "box-push-fixed")},
    **{f"{task}__ours__mujoco_seed{s}": S40 / "evals" / f"wr_{task}_ours_seed{s}.json"
       for task, seeds in (("box-flip-push", range(1, 11)), ("multi-push-random", range(1, 5)),
                           ("multi-push-fixed", range(1, 5))) for s in seeds},
    **{f"{task}__{method}__mujoco": S40 / "baselines" / f"wr_{task}__{method}__mujoco.json"
       for task in ("box-flip-push", "multi-push-random", "multi-push-fixed", "box-push-fixed")
       for method in ("planning", "flow", "random-location")},
    **{f"{task}__{method}__pybullet": HERE.parent / "pybullet" / "evals" / f"wr_{task}__{method}__pybullet.json"
       for task in ("box-push-random", "box-flip-push", "multi-push-random", "multi-push-fixed", "box-push-fixed")
       for method in ("planning", "flow", "random-location")},
    **{f"{task}__ours__pybullet_seed{s}": S40 / "evals" / f"wr_{task}_ours_pybullet_seed{s}.json"
       for task, seeds in (("box-flip-push", range(3)), ("multi-push-random", range(2))) for s in seeds},
}
TASKS = ("box-flip-push", "multi-push-random", "multi-push-fixed")

totals = {(task, sim): [0, 0, 0, 0, 0, 0] for task in TASKS for sim in ("mujoco", "pybullet")}  # ours over the seeds paired: wins 0.1.41, 0.1.42, episodes,
# seeds, episodes won by 0.1.41 only, by 0.1.42 only
for cell, old in CELLS.items():
    new = HERE / "evals" / f"d42_{cell}.json"
    if not (new.is_file() and old.is_file()):
        continue
    a, b = load(old), load(new)
    only_old, only_new = paired(old, new)
    won = [sum(e["success"] for e in d["per_episode"]) for d in (a, b)]
    task, method, sim = cell.split("__")
    sim = sim.split("_")[0]
    if (task, sim) in totals and method == "ours":
        add = (won[0], won[1], len(b["per_episode"]), 1, len(only_old), len(only_new))
        totals[task, sim] = [t + x for t, x in zip(totals[task, sim], add, strict=True)]
    print(f"{cell}: {won[0]} -> {won[1]} of {len(b['per_episode'])} ({100 * a['success_rate']:.1f} -> "
          f"{100 * b['success_rate']:.1f} %); walks {a['walks']} -> {b['walks']}; falls {a['falls']} -> {b['falls']}; "
          f"unreachable {a['unreachable']} -> {b['unreachable']}; mean final flow {100 * a['mean_final_flow_m']:.1f} -> "
          f"{100 * b['mean_final_flow_m']:.1f} cm; won by 0.1.41 only {only_old}, by 0.1.42 only {only_new}; "
          f"McNemar p = {mcnemar_p(len(only_old), len(only_new)):.3f}; heading {b['walk_heading']}")
for (task, sim), (old_won, new_won, n, seeds, only_old, only_new) in totals.items():
    if seeds:
        print(f"{task}, ours, {sim}, {seeds} seeds: {old_won} -> {new_won} of {n} ({100 * old_won / n:.1f} -> "
              f"{100 * new_won / n:.1f} %); {only_new} gained, {only_old} lost; McNemar p = "
              f"{mcnemar_p(only_old, only_new):.3f}")

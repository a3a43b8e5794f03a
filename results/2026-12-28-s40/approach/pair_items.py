"""Pairs today's items/ and PyBullet runs (walking closer with the push-reach test) with the same episodes without
walking and with session 39's walking alone (the references of session 39's walk/pair_items.py). Prints wins,
walks and the episodes each side wins alone; checks that both acted with the same policy file.

    python results/2026-12-28-s40/approach/pair_items.py
"""
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
RESULTS = HERE.parents[1]
sys.path.insert(0, str(RESULTS.parent / "tools"))
from summarise_screens import load, mcnemar_p, paired  # noqa: E402

S39 = RESULTS / "2026-12-27-s39" / "walk"
RECHECK, FULL = RESULTS / "2026-12-21-s25" / "recheck", RESULTS / "2026-12-21-s25" / "full"
ROWS = {  # name: (without walking, walking alone (session 39), walking with the push-reach test (today))
    "box-push-fixed__ours__mujoco": FULL / "box-push-fixed__ours__mujoco__full.json",
    "box-push-random__ours__right": RECHECK / "box-push-random__ours__right.json",
    "box-push-random__ours-left-leg__right": RECHECK / "box-push-random__ours-left-leg__right.json",
    "box-push-random__random-location__mujoco": S39 / "items" / "box-push-random__random-location__mujoco.json",
    "box-push-random__flow__mujoco": S39 / "items" / "box-push-random__flow__mujoco.json"}
ROWS = {name: (base, S39 / "items" / f"wc_{name}.json", HERE / "items" / f"wr_{name}.json")
        for name, base in ROWS.items()}
ROWS["box-push-random__ours__pybullet"] = (FULL / "box-push-random__ours__pybullet__full.json",
                                           S39 / "items" / "wc_box-push-random__ours__pybullet.json",
                                           HERE / "evals" / "wr_box-push-random_ours_pybullet_seed0.json")
for seed in (0, 1, 2):
    ROWS[f"box-flip-push_pybullet_seed{seed}"] = (
        RESULTS / "2026-12-26-s38" / "flip" / "pybullet" / f"r1r2_seed{seed}.json",
        S39 / "evals" / f"wc_box-flip-push_pybullet_seed{seed}.json",
        HERE / "evals" / f"wr_box-flip-push_ours_pybullet_seed{seed}.json")
for seed in (0, 1):
    ROWS[f"multi-push-random_pybullet_seed{seed}"] = (
        RESULTS / "2026-12-24-s35" / "pybullet" / f"rerank_multi-push-random_seed{seed}.json",
        S39 / "evals" / f"wc_multi-push-random_pybullet_seed{seed}.json",
        HERE / "evals" / f"wr_multi-push-random_ours_pybullet_seed{seed}.json")
for name, (base, walked, today) in ROWS.items():
    if not today.is_file():
        print(f"{name}: not run yet")
        continue
    if len({load(f)["checkpoint_sha256"] for f in (base, walked, today)}) != 1:
        raise ValueError(f"{name}: the three runs acted with different policy files")
    won = [sum(e["success"] for e in load(f)["per_episode"]) for f in (base, walked, today)]
    parts = []
    for label, reference in (("without walking", base), ("walking alone", walked)):
        a, b = paired(reference, today)
        parts.append(f"against {label} {len(b)} gained / {len(a)} lost, p = {mcnemar_p(len(a), len(b)):.3f}")
    print(f"{name}: {won[0]} (no walks) / {won[1]} (walks) / {won[2]} (walks + push reach) of 40; walks "
          f"{load(today)['walks']}; " + "; ".join(parts))

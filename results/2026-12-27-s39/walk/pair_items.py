"""Pairs walk/items/ and the PyBullet walk runs with the same episodes without walking: session 25's rows of the same
policy files, for random-location and flow today's runs without the flag, and in PyBullet sessions 38's and 35's
runs of the default acting path. Prints wins, walks and the episodes each side wins alone.

    python results/2026-12-27-s39/walk/pair_items.py
"""
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
RESULTS = HERE.parents[1]
sys.path.insert(0, str(RESULTS.parent / "tools"))
from summarise_screens import load, mcnemar_p, paired  # noqa: E402

RECHECK, FULL = RESULTS / "2026-12-21-s25" / "recheck", RESULTS / "2026-12-21-s25" / "full"
PAIRS = {  # the issue's rows of the bundled policies (their files' sha256 are checked below)
    "box-push-fixed__ours__mujoco": FULL / "box-push-fixed__ours__mujoco__full.json",
    "box-push-random__ours__pybullet": FULL / "box-push-random__ours__pybullet__full.json",
    "box-push-random__ours__right": RECHECK / "box-push-random__ours__right.json",
    "box-push-random__ours-left-leg__right": RECHECK / "box-push-random__ours-left-leg__right.json"} | {
    name: HERE / "items" / f"{name}.json" for name in (
        "box-push-random__random-location__mujoco", "box-push-random__flow__mujoco")}
WALKED = {name: HERE / "items" / f"wc_{name}.json" for name in PAIRS}
for seed in (0, 1, 2):  # PyBullet, the default acting path (policy + ranker)
    name = f"box-flip-push_pybullet_seed{seed}"
    PAIRS[name] = RESULTS / "2026-12-26-s38" / "flip" / "pybullet" / f"r1r2_seed{seed}.json"
    WALKED[name] = HERE / "evals" / f"wc_{name}.json"
for seed in (0, 1):
    name = f"multi-push-random_pybullet_seed{seed}"
    PAIRS[name] = RESULTS / "2026-12-24-s35" / "pybullet" / f"rerank_multi-push-random_seed{seed}.json"
    WALKED[name] = HERE / "evals" / f"wc_{name}.json"
for name, base in PAIRS.items():
    walked = WALKED[name]
    if not (walked.is_file() and base.is_file()):
        print(f"{name}: not run yet")
        continue
    if load(base)["checkpoint_sha256"] != load(walked)["checkpoint_sha256"]:
        raise ValueError(f"{name}: {base} acted with another policy file than {walked}")
    a, b = paired(base, walked)
    won = [sum(e["success"] for e in load(f)["per_episode"]) for f in (base, walked)]
    print(f"{name}: {won[0]} -> {won[1]} of 40; walks {load(walked)['walks']}; won without walking only {a}, "
          f"with walking only {b}; McNemar p = {mcnemar_p(len(a), len(b)):.3f}")

"""Prints each eval JSON under this folder against the shipped tracker's row (session 27) and the ground-truth row
of its task (the same seed-0 episodes), paired: successes, and episodes gained and lost."""

import glob
import json
import os

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
S27 = "results/2026-12-22-s27/registration/{}_ours_tracking_seed0_full40.json"
SHORT = {"box-push-random": "bpr", "box-flip-push": "flip", "multi-push-fixed": "mpf", "multi-push-random": "mpr"}
GROUND_TRUTH = {
    "box-push-random": "results/2026-12-21-s25/full/box-push-random__ours__mujoco__full.json",
    "multi-push-random": "results/2026-12-21-s24/full/multi-push-random__ours__mujoco__full.json",
    "multi-push-fixed": "results/2026-12-21-s24/full/multi-push-fixed__ours__mujoco__full.json",
    "box-flip-push": "results/2026-12-21-s22/full/box-flip-push__ours__mujoco__full.json",
}


def wins(path):
    return [e["success"] for e in json.load(open(os.path.join(ROOT, path)))["per_episode"]]


for path in sorted(glob.glob(os.path.join(HERE, "*", "*.json"))):
    r = json.load(open(path))
    if r["seed"] != 0 or r["sim"] != "mujoco" or r["episodes"] != 40:
        continue
    b = [e["success"] for e in r["per_episode"]]
    a, g = wins(S27.format(SHORT[r["task"]])), wins(GROUND_TRUTH[r["task"]])
    print(f"{os.path.relpath(path, HERE)}: {sum(b)} / 40 (falls {r['falls']}, unreachable {r['unreachable']});"
          f" shipped tracker {sum(a)} (gained {sum(y and not x for x, y in zip(a, b, strict=True))},"
          f" lost {sum(x and not y for x, y in zip(a, b, strict=True))}); simulator's pose {sum(g)}")

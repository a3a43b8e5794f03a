"""Prints each eval JSON here against the ground-truth row of its task (same seed-0 episodes), paired."""

import glob
import json
import os

HERE = os.path.dirname(os.path.abspath(__file__))
GROUND_TRUTH = {  # the shipped policies' rows with the simulator's poses (the same files, code and episodes)
    ("box-push-random", "mujoco", 0): "results/2026-12-21-s25/full/box-push-random__ours__mujoco__full.json",
    ("box-push-random", "pybullet", 0): "results/2026-12-21-s25/full/box-push-random__ours__pybullet__full.json",
    ("multi-push-random", "mujoco", 0): "results/2026-12-21-s24/full/multi-push-random__ours__mujoco__full.json",
    ("multi-push-fixed", "mujoco", 0): "results/2026-12-21-s24/full/multi-push-fixed__ours__mujoco__full.json",
    ("box-flip-push", "mujoco", 0): "results/2026-12-21-s22/full/box-flip-push__ours__mujoco__full.json",
    ("box-push-random", "mujoco", 1): "results/2026-12-21-s25/bpr-spec/bpr_spec_2000_box-push-random_seed1_full40.json",
    ("multi-push-random", "mujoco", 1):
        "results/2026-12-21-s23/flat-ft/mpr_long_2200_multi-push-random_seed1_full40.json",
}
ROOT = os.path.join(HERE, "..", "..", "..")
for path in sorted(glob.glob(os.path.join(HERE, "*.json"))):
    r = json.load(open(path))
    g = json.load(open(os.path.join(ROOT, GROUND_TRUTH[r["task"], r["sim"], r["seed"]])))
    assert g["checkpoint_sha256"] == r["checkpoint_sha256"], path
    a = [e["success"] for e in g["per_episode"]]
    b = [e["success"] for e in r["per_episode"]]
    lo, hi = r["ci95"]
    print(f"{os.path.basename(path)}: {r['sim']}, seed {r['seed']}, {r['pose_source']}, {100 * r['success_rate']:.1f} % ({100 * lo:.0f}-{100 * hi:.0f}),"
          f" flow {100 * r['mean_final_flow_m']:.1f} cm, unreachable {r['unreachable']}; ground truth"
          f" {100 * g['success_rate']:.1f} %; both {sum(x and y for x, y in zip(a, b, strict=True))},"
          f" ground truth only {sum(x and not y for x, y in zip(a, b, strict=True))},"
          f" camera only {sum(y and not x for x, y in zip(a, b, strict=True))}")

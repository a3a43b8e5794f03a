"""How much of a box's motion comes before the foot's touch: the way in (lift, approach) against the whole primitive.

    python tools/approach_share.py --task box-push-random --method ours --episodes 10
    python tools/approach_share.py --task box-push-random --method planning --episodes 10

Runs episodes 0..N-1 of seed 0 (MuJoCo, proxy fidelity, behind the reachability filter, as `legmanip eval`), with
the task's bundled policy for a learned method (or `--checkpoint`). For every primitive that ran, it compares the
object's planar displacement from the step's start to the moment the foot begins its touch segment (pre-contact
point -> contact) with its displacement over the whole primitive. Prints one JSON line: the medians (cm), the
share of moving primitives (> 5 mm) that moved the box mostly before the touch, and the sum of the first over the
sum of the second. A policy that pushes with its commanded motion has that share near 0.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import bundled_checkpoint, make_policy, reset_seed, with_reach_filter
from legmanip.methods import method_legs
from legmanip.tasks import episodes

sys.path.insert(0, str(Path(__file__).parent))
from tip_onset import step_sampled  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--task", default="box-push-random")
    parser.add_argument("--method", default="ours")
    parser.add_argument("--checkpoint", default=None)
    parser.add_argument("--episodes", type=int, default=10)
    args = parser.parse_args()

    env = LegManipEnv(EnvConfig(task=args.task, sim="mujoco", fidelity="proxy", legs=method_legs(args.method)))
    checkpoint = args.checkpoint or (bundled_checkpoint(args.task, args.method) if args.method != "planning" else None)
    policy = make_policy(args.method, args.task, checkpoint, 0, env.executor_config.motion_scale_m)
    policy = with_reach_filter(policy, args.method, env, enabled=True)
    before_touch, whole = [], []
    for i, episode in enumerate(episodes(env.task, args.episodes, 0)):
        obs, info = env.reset(seed=reset_seed(0, i), options={"episode": episode})
        done = info["is_success"]
        while not done:
            action = policy.act(pcpolicy.Observation.from_dict(obs))
            start = env.scene.sim.object_pose(env.scene.object_name)
            t0 = env.scene.sim.time
            (obs, _, terminated, truncated, info), samples = step_sampled(env, action)
            done = terminated or truncated
            if info["unreachable"] or not samples:
                continue
            t_touch = t0 + info["primitive"]["phase_start_s"]["touch"]  # when the foot began its touch segment
            at_touch = [pose for t, pose, _ in samples if t <= t_touch]
            pose_touch = at_touch[-1] if at_touch else start
            end = env.scene.sim.object_pose(env.scene.object_name)
            before_touch.append(float(np.linalg.norm(pose_touch[:2, 3] - start[:2, 3])))
            whole.append(float(np.linalg.norm(end[:2, 3] - start[:2, 3])))
    env.close()
    moving = [(b, w) for b, w in zip(before_touch, whole, strict=True) if w > 0.005]
    print(json.dumps({
        "task": args.task, "method": args.method, "checkpoint": str(checkpoint) if checkpoint else None,
        "episodes": args.episodes, "primitives": len(whole),
        "approach_clearance_m": env.executor_config.approach_clearance_m,
        "median_move_before_touch_cm": round(100 * float(np.median(before_touch)), 2) if whole else None,
        "median_move_cm": round(100 * float(np.median(whole)), 2) if whole else None,
        "moving_primitives": len(moving),
        "share_moved_mostly_before_touch": round(float(np.mean([b > 0.5 * w for b, w in moving])), 2) if moving
        else None,
        "sum_before_touch_over_sum": round(sum(before_touch) / max(sum(whole), 1e-9), 2)}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Where a policy misses: position against orientation error at the end of each episode.

    python tools/miss_breakdown.py --task multi-push-random --checkpoint runs/mpr_ours_6000_policy.pt --episodes 12

Runs `--episodes` episodes of seed 0 (MuJoCo, `--fidelity`, held-out split for multi-object tasks) with the
policy behind the reachability filter, and prints one JSON line per episode: the object, success, mean flow,
the planar position error (m) and the rotation error (deg) to the goal pose, and the steps taken.
"""

from __future__ import annotations

import argparse
import json

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import make_policy, reset_seed, with_reach_filter
from legmanip.methods import method_legs
from legmanip.tasks import episodes
from ptreg.metrics import rotation_error_deg


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--task", default="multi-push-random")
    parser.add_argument("--method", default="ours")
    parser.add_argument("--checkpoint", default=None)
    parser.add_argument("--fidelity", default="proxy", choices=("proxy", "full"))
    parser.add_argument("--episodes", type=int, default=12)
    args = parser.parse_args()

    env = LegManipEnv(EnvConfig(task=args.task, sim="mujoco", fidelity=args.fidelity, legs=method_legs(args.method),
                                task_overrides=(("object_split", "test"),)))
    policy = make_policy(args.method, args.task, args.checkpoint, 0, env.executor_config.motion_scale_m)
    policy = with_reach_filter(policy, args.method, env, enabled=True)
    for i, episode in enumerate(episodes(env.task, args.episodes, 0, object_names=env._object_names())):
        obs, info = env.reset(seed=reset_seed(0, i), options={"episode": episode})
        done, steps = info["is_success"], 0
        while not done:
            action = policy.act(pcpolicy.Observation.from_dict(obs))
            obs, _, terminated, truncated, info = env.step(pcpolicy.spaces.encode_action(action, env.config.legs))
            steps += 1
            done = terminated or truncated
        pose, goal = env.scene.object_pose(), env.scene.goal_pose
        print(json.dumps({"episode": i, "object": episode.obj.name, "success": bool(info["is_success"]),
                          "mean_flow_m": round(info["mean_flow_m"], 3),
                          "position_error_m": round(float(np.linalg.norm(pose[:2, 3] - goal[:2, 3])), 3),
                          "rotation_error_deg": round(rotation_error_deg(pose, goal), 1),
                          "steps": steps}), flush=True)
    env.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

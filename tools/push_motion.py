"""How each object moves under a method's pushes: tilt (roll/pitch) and turn (yaw) from its start pose.

    python tools/push_motion.py --task multi-push-fixed --method planning --episodes 40

Runs `--episodes` episodes of seed 0 (`--sim`, default MuJoCo; `--fidelity`; the held-out split for multi-object
tasks; `--only` keeps the episodes of the named objects) as
`legmanip eval` does, the policy behind the reachability filter. After every step it records the object's tilt
(deg: the angle between its start and current up axes, so a roll onto another face shows as a large tilt), its
turn about the vertical (deg), its planar travel (cm), the mean flow (cm) and whether the contact was
unreachable. Prints one JSON line per episode, then one summary line per object: episodes, successes, how many
ended tipped (final tilt over `--tipped-deg`), the median final tilt and |turn|, and the unreachable steps.
"""

from __future__ import annotations

import argparse
import json
from collections import defaultdict

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import make_policy, reset_seed, with_reach_filter
from legmanip.methods import method_legs
from legmanip.tasks import episodes


def tilt_and_turn_deg(start: np.ndarray, pose: np.ndarray) -> tuple[float, float]:
    """Returns (tilt, turn) in degrees of world pose `pose` (4x4) from world pose `start` (4x4): the angle
    between the two up axes, and the rotation about the world vertical of the object's x axis."""
    up_start, up_now = start[:3, 2], pose[:3, 2]
    tilt = float(np.degrees(np.arccos(np.clip(up_start @ up_now, -1.0, 1.0))))
    x_start, x_now = start[:2, 0], pose[:2, 0]
    turn = float(np.degrees(np.arctan2(x_start[0] * x_now[1] - x_start[1] * x_now[0], x_start @ x_now)))
    return tilt, turn


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--task", default="multi-push-fixed")
    parser.add_argument("--method", default="planning")
    parser.add_argument("--checkpoint", default=None)
    parser.add_argument("--fidelity", default="proxy", choices=("proxy", "full"))
    parser.add_argument("--episodes", type=int, default=40)
    parser.add_argument("--tipped-deg", type=float, default=20.0)
    parser.add_argument("--sim", default="mujoco", choices=("mujoco", "pybullet"))
    parser.add_argument("--only", default="", help="comma-separated object names: run only their episodes")
    args = parser.parse_args()

    split = (("object_split", "test"),) if args.task.startswith("multi-") else ()
    env = LegManipEnv(EnvConfig(task=args.task, sim=args.sim, fidelity=args.fidelity, legs=method_legs(args.method),
                                task_overrides=split))
    policy = make_policy(args.method, args.task, args.checkpoint, 0, env.executor_config.motion_scale_m)
    policy = with_reach_filter(policy, args.method, env, enabled=True)
    only = {name for name in args.only.split(",") if name}
    unknown = only - set(env._object_names())
    if unknown:
        parser.error(f"--only names unknown objects {sorted(unknown)}; known: {sorted(env._object_names())}")
    by_object: dict[str, list[dict]] = defaultdict(list)
    for i, episode in enumerate(episodes(env.task, args.episodes, 0, object_names=env._object_names())):
        if only and episode.obj.name not in only:
            continue
        obs, info = env.reset(seed=reset_seed(0, i), options={"episode": episode})
        start = env.scene.start_pose
        done, steps = info["is_success"], []
        while not done:
            action = policy.act(pcpolicy.Observation.from_dict(obs))
            obs, _, terminated, truncated, info = env.step(pcpolicy.spaces.encode_action(action, env.config.legs))
            pose = env.scene.object_pose()
            tilt, turn = tilt_and_turn_deg(start, pose)
            steps.append({"tilt_deg": round(tilt, 1), "turn_deg": round(turn, 1),
                          "travel_cm": round(100 * float(np.linalg.norm(pose[:2, 3] - start[:2, 3])), 1),
                          "flow_cm": round(100 * info["mean_flow_m"], 1), "unreachable": info["unreachable"]})
            done = terminated or truncated
        record = {"episode": i, "object": episode.obj.name, "success": bool(info["is_success"]), "steps": steps}
        by_object[episode.obj.name].append(record)
        print(json.dumps(record), flush=True)
    env.close()

    for name, records in sorted(by_object.items()):
        final = [r["steps"][-1] for r in records]
        print(json.dumps({
            "object": name, "episodes": len(records), "successes": sum(r["success"] for r in records),
            "tipped": sum(s["tilt_deg"] > args.tipped_deg for s in final),
            "median_final_tilt_deg": round(float(np.median([s["tilt_deg"] for s in final])), 1),
            "median_final_abs_turn_deg": round(float(np.median([abs(s["turn_deg"]) for s in final])), 1),
            "unreachable_steps": sum(s["unreachable"] for r in records for s in r["steps"])}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

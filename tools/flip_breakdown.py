"""Where a flip policy misses: which face of the box ends up, and how far off it is.

    python tools/flip_breakdown.py --method ours --checkpoint runs/flip_plan/policies/policy_0006800.pt --episodes 20

Runs `--episodes` episodes of box-flip-push, seed 0 (MuJoCo, `--fidelity`), with the policy behind the
reachability filter, as `legmanip eval` does. After every step it records which box face is up: the goal's
(the flip went the right way), the start's (no flip yet), the opposite of the goal's (the box went over the
wrong way, or on past the goal face), or another (it tipped forward or backward), and the height of the chosen
contact above the lowest observed object point (cm) and the push (the action's motion, base frame, in [-1, 1]).
Prints one JSON line per episode, then a summary line with the counts; for the episodes that end goal face up,
the median planar position error (cm) and rotation error (deg) left to the goal pose; the median rotation error
just after the step that first brings the goal face up (with that face up, it is mostly the turn about the vertical
that the flip left); and, for the steps taken from the start face, by the face they left up: the median contact
height, the median lateral share of the push (|y| / (|x| + |y|)), and how many pushed toward the side that the
goal turns the box's top to. A goal rotation of +90 deg about the robot's x axis (`flip_rad` > 0, which
`legmanip.tasks` calls a left flip) takes the top to -y.
"""

from __future__ import annotations

import argparse
import json

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import make_policy, reset_seed, with_reach_filter
from legmanip.methods import method_legs
from legmanip.tasks import episodes, parse_task_overrides
from ptreg.metrics import rotation_error_deg


def up_face(rotation: np.ndarray) -> tuple[int, int]:
    """Returns (body axis index, sign) of the box face pointing up, for a 3x3 object-to-world rotation."""
    axis = int(np.argmax(np.abs(rotation[2])))
    return axis, int(np.sign(rotation[2, axis]))


def face_label(pose: np.ndarray, start: np.ndarray, goal: np.ndarray) -> str:
    """Returns 'goal', 'start', 'opposite' (of the goal's) or 'other': which face of the box is up in `pose`."""
    face, goal_face, start_face = up_face(pose[:3, :3]), up_face(goal[:3, :3]), up_face(start[:3, :3])
    if face == goal_face:
        return "goal"
    if face == start_face:
        return "start"
    if face == (goal_face[0], -goal_face[1]):
        return "opposite"
    return "other"


def flip_env_and_policy(method: str, checkpoint: str | None, fidelity: str, approach_clearance: float | None,
                        task_overrides: tuple = ()):
    """Returns the box-flip-push env (MuJoCo) and the method's policy behind the reachability filter, as
    `legmanip eval` runs them; `approach_clearance` (m) replaces the task's legctl approach clearance (None keeps
    it; 0 is the straight approach); `task_overrides` ((name, value), ...) change task settings."""
    overrides = () if approach_clearance is None else (("approach_clearance_m", approach_clearance),)
    env = LegManipEnv(EnvConfig(task="box-flip-push", sim="mujoco", fidelity=fidelity, legs=method_legs(method),
                                executor_overrides=overrides, task_overrides=task_overrides))
    policy = make_policy(method, "box-flip-push", checkpoint, 0, env.executor_config.motion_scale_m)
    return env, with_reach_filter(policy, method, env, enabled=True)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--method", default="ours")
    parser.add_argument("--checkpoint", default=None)
    parser.add_argument("--fidelity", default="proxy", choices=("proxy", "full"))
    parser.add_argument("--episodes", type=int, default=20)
    parser.add_argument("--approach-clearance", type=float, default=None,
                        help="override legctl's ControllerConfig.approach_clearance (m); 0 = straight approach")
    parser.add_argument("--task-set", action="append", default=None, metavar="NAME=VALUE",
                        help="override a task setting, as `legmanip eval --task-set` (e.g. object_friction=0.7)")
    args = parser.parse_args()
    try:
        task_overrides = parse_task_overrides(args.task_set)
    except ValueError as error:
        parser.error(str(error))

    env, policy = flip_env_and_policy(args.method, args.checkpoint, args.fidelity, args.approach_clearance,
                                      task_overrides)
    rows = []
    for i, episode in enumerate(episodes(env.task, args.episodes, 0)):
        obs, info = env.reset(seed=reset_seed(0, i), options={"episode": episode})
        scene = env.scene
        start = scene.sim.object_pose(scene.object_name)
        done, faces, heights, motions, turns = info["is_success"], [], [], [], []
        while not done:
            observation = pcpolicy.Observation.from_dict(obs)
            action = policy.act(observation)
            points = observation.object_points
            heights.append(float(points[action.point_index, 2] - points[:, 2].min()))
            motions.append([round(float(m), 2) for m in action.motion])
            obs, _, terminated, truncated, info = env.step(pcpolicy.spaces.encode_action(action, env.config.legs))
            now = scene.sim.object_pose(scene.object_name)
            faces.append(face_label(now, start, scene.goal_pose))
            turns.append(round(float(rotation_error_deg(now[:3, :3], scene.goal_pose[:3, :3])), 1))
            done = terminated or truncated
        pose = scene.sim.object_pose(scene.object_name)
        rows.append({
            "index": i, "flip": "left" if episode.flip_rad > 0 else "right", "success": bool(info["is_success"]),
            "mean_flow_m": round(float(info["mean_flow_m"]), 4), "faces": faces,
            "contact_height_cm": [round(100 * h, 1) for h in heights], "motion": motions,
            "position_error_cm": round(100 * float(np.linalg.norm(pose[:2, 3] - scene.goal_pose[:2, 3])), 1),
            "rotation_error_deg": round(float(rotation_error_deg(pose[:3, :3], scene.goal_pose[:3, :3])), 1),
            "rotation_error_deg_by_step": turns,
        })
        print(json.dumps(rows[-1]), flush=True)

    on_goal_face = [r for r in rows if r["faces"][-1] == "goal"]
    first_up = [r["rotation_error_deg_by_step"][r["faces"].index("goal")] for r in rows if "goal" in r["faces"]]
    labels = ("goal", "start", "opposite", "other")
    from_start: dict[str, list[float]] = {label: [] for label in labels}
    lateral_share: dict[str, list[float]] = {label: [] for label in labels}
    toward_flip: dict[str, int] = dict.fromkeys(labels, 0)
    for r in rows:
        before = ["start"] + r["faces"][:-1]
        flip_side = -1.0 if r["flip"] == "left" else 1.0  # the y direction the goal turns the top to
        for face_before, face_after, height, motion in zip(before, r["faces"], r["contact_height_cm"], r["motion"],
                                                           strict=True):
            if face_before == "start":
                from_start[face_after].append(height)
                lateral_share[face_after].append(abs(motion[1]) / max(abs(motion[0]) + abs(motion[1]), 1e-9))
                toward_flip[face_after] += int(motion[1] * flip_side > 0)
    print(json.dumps({
        "method": args.method, "checkpoint": args.checkpoint, "fidelity": args.fidelity, "episodes": len(rows),
        "approach_clearance_m": env.executor.controller_config.approach_clearance,
        "task_overrides": dict(task_overrides) or None,
        "success": sum(r["success"] for r in rows),
        "ever_goal_face_up": sum("goal" in r["faces"] for r in rows),
        "ever_opposite_face_up": sum("opposite" in r["faces"] for r in rows),
        "ever_other_face_up": sum("other" in r["faces"] for r in rows),
        "final_face": {label: sum(r["faces"][-1] == label for r in rows)
                       for label in ("goal", "start", "opposite", "other")},
        "goal_face_median_position_error_cm": float(np.median([r["position_error_cm"] for r in on_goal_face]))
        if on_goal_face else None,
        "goal_face_median_rotation_error_deg": float(np.median([r["rotation_error_deg"] for r in on_goal_face]))
        if on_goal_face else None,
        "median_rotation_error_deg_when_goal_face_first_up": float(np.median(first_up)) if first_up else None,
        "steps_from_start_face": {label: len(h) for label, h in from_start.items()},
        "from_start_face_median_contact_height_cm": {label: float(np.median(h)) if h else None
                                                     for label, h in from_start.items()},
        "from_start_face_median_lateral_share": {label: round(float(np.median(s)), 2) if s else None
                                                 for label, s in lateral_share.items()},
        "from_start_face_toward_flip_side": toward_flip,
    }))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""How a box starts to tip in box-flip-push: for each step taken from the start face, when the tilt passed 5 deg,
about which axis, and where the foot was then.

    python tools/tip_onset.py --method planning --episodes 12                          # legctl's approach
    python tools/tip_onset.py --method planning --episodes 12 --approach-clearance 0   # the straight approach

Runs episodes 0..N-1 of seed 0 (MuJoCo, proxy fidelity, behind the reachability filter, as `legmanip eval`).
During every primitive it samples the object pose and the manipulating foot every 10 ms. For each step from
the start face it prints one JSON line: the face the step left up (as tools/flip_breakdown.py labels it), the
time from the primitive's start to the 5 deg tilt (s), the rotation axis of the object by then (robot base
frame; a sideways flip turns about x, a forward or backward tip about y), the yaw by then (deg), and the foot
position then in the object's frame at the step's start (cm; x is the box's long axis at the start pose).
A summary line counts the steps by the face they left and gives the median onset time and |axis y| for each.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

import pcpolicy
from legmanip.env import LegManipEnv
from legmanip.evaluate import reset_seed
from legmanip.geometry import quat_to_matrix
from legmanip.tasks import episodes

sys.path.insert(0, str(Path(__file__).parent))
from flip_breakdown import face_label, flip_env_and_policy  # noqa: E402


def rotation_axis(rotation: np.ndarray) -> np.ndarray:
    """Returns the unit axis (3,) of a 3x3 rotation (any unit vector for the identity)."""
    axis = np.array([rotation[2, 1] - rotation[1, 2], rotation[0, 2] - rotation[2, 0], rotation[1, 0] - rotation[0, 1]])
    return axis / max(np.linalg.norm(axis), 1e-12)


def yaw_between(before: np.ndarray, after: np.ndarray) -> float:
    """Returns the turn (deg) about world z of the object's x axis between two 3x3 rotations."""
    a, b = before[:2, 0], after[:2, 0]
    return float(np.degrees(np.arctan2(a[0] * b[1] - a[1] * b[0], a @ b)))


def step_sampled(env: LegManipEnv, action: pcpolicy.Action, every: int = 10):
    """Returns env.step's result for `action` and [(time s, object pose 4x4, foot (3,) world m)] sampled every
    `every` simulator ticks of the primitive."""
    sim, model = env.scene.sim, env.executor.model
    leg_index, samples, plain_step, ticks = model.leg_index(action.leg), [], sim.step, [0]

    def sampling_step(torques) -> None:
        plain_step(torques)
        ticks[0] += 1
        if ticks[0] % every == 0:
            state = sim.state()
            foot = model.foot_positions_world(state.base_pos, state.base_quat, state.q)[leg_index]
            samples.append((sim.time, sim.object_pose(env.scene.object_name), foot.copy()))

    sim.step = sampling_step
    try:
        return env.step(pcpolicy.spaces.encode_action(action, env.config.legs)), samples
    finally:
        sim.step = plain_step


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--method", default="planning")
    parser.add_argument("--checkpoint", default=None)
    parser.add_argument("--episodes", type=int, default=12)
    parser.add_argument("--approach-clearance", type=float, default=None,
                        help="override legctl's ControllerConfig.approach_clearance (m); 0 = straight approach")
    args = parser.parse_args()

    env, policy = flip_env_and_policy(args.method, args.checkpoint, "proxy", args.approach_clearance)
    executor = env.executor
    rows = []
    for i, episode in enumerate(episodes(env.task, args.episodes, 0)):
        obs, info = env.reset(seed=reset_seed(0, i), options={"episode": episode})
        scene, sim = env.scene, env.scene.sim
        start = sim.object_pose(scene.object_name)
        done, step_index = info["is_success"], 0
        while not done:
            observation = pcpolicy.Observation.from_dict(obs)
            action = policy.act(observation)
            before = sim.object_pose(scene.object_name)
            base_rotation = quat_to_matrix(sim.state().base_quat)
            (obs, _, terminated, truncated, info), samples = step_sampled(env, action)
            if face_label(before, start, scene.goal_pose) == "start":
                row = {"episode": i, "step": step_index,
                       "left_up": face_label(sim.object_pose(scene.object_name), start, scene.goal_pose),
                       "motion": [round(float(m), 2) for m in action.motion], "onset": None}
                for t, pose, foot in samples:
                    turned = pose[:3, :3] @ before[:3, :3].T  # world-frame rotation since the step began
                    if np.degrees(np.arccos(np.clip(turned[2, 2], -1.0, 1.0))) > 5.0:
                        foot_object = (np.linalg.inv(before) @ np.append(foot, 1.0))[:3]
                        row["onset"] = {"t_s": round(t - samples[0][0], 2),
                                        "axis_base": np.round(base_rotation.T @ rotation_axis(turned), 2).tolist(),
                                        "yaw_deg": round(yaw_between(before[:3, :3], pose[:3, :3]), 1),
                                        "foot_in_object_cm": np.round(100 * foot_object, 1).tolist()}
                        break
                rows.append(row)
                print(json.dumps(row), flush=True)
            done = terminated or truncated
            step_index += 1
    env.close()

    summary = {"method": args.method, "checkpoint": args.checkpoint, "episodes": args.episodes,
               "approach_clearance_m": executor.controller_config.approach_clearance, "by_face_left_up": {}}
    for face in ("goal", "start", "opposite", "other"):
        tipped = [r["onset"] for r in rows if r["left_up"] == face and r["onset"]]
        summary["by_face_left_up"][face] = {
            "steps": sum(r["left_up"] == face for r in rows), "tilted_past_5deg": len(tipped),
            "median_onset_s": float(np.median([o["t_s"] for o in tipped])) if tipped else None,
            "median_abs_axis_y": float(np.median([abs(o["axis_base"][1]) for o in tipped])) if tipped else None}
    print(json.dumps(summary), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

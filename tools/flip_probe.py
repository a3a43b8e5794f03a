"""Can one primitive tip a box in box-flip-push? Lateral pushes at its top edges, one primitive from each reset.

    python tools/flip_probe.py --friction 0.5 --legs FL FR --vertical 0.0 -0.3   # session 4: no push tilted a box
    python tools/flip_probe.py --friction 1.0 --legs FL --vertical 0.0 0.3       # session 4: 12 of 16 tipped 90 deg

For episodes `--episodes A B` of seed 0 (proxy fidelity, MuJoCo), every leg, both lateral directions, each
vertical motion component and two contact heights (the top edge and 80 % of the height), prints one JSON line
per push: the tilt of the box's up axis (deg), the mean flow to the goal after it (m), and whether the
contact was out of reach.
"""

from __future__ import annotations

import argparse
import json

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.tasks import episodes


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--friction", type=float, default=1.0, help="object friction (x 1.0 ground)")
    parser.add_argument("--legs", nargs="+", default=["FL"])
    parser.add_argument("--vertical", type=float, nargs="+", default=[0.0, 0.3],
                        help="vertical motion components in [-1, 1] (+ up)")
    parser.add_argument("--episodes", type=int, nargs=2, default=[0, 2], metavar=("A", "B"))
    args = parser.parse_args()

    env = LegManipEnv(EnvConfig(task="box-flip-push", sim="mujoco", fidelity="proxy", legs=("FL", "FR"),
                                task_overrides=(("object_friction", args.friction),)))
    drawn = episodes(env.task, args.episodes[1], 0)
    for i in range(*args.episodes):
        for leg in args.legs:
            for side in (1.0, -1.0):  # push toward +y from the right edge, or toward -y from the left edge
                for vertical in args.vertical:
                    for height_fraction in (1.0, 0.8):
                        obs, _ = env.reset(seed=i, options={"episode": drawn[i]})
                        points = pcpolicy.Observation.from_dict(obs).object_points
                        low, high = points[:, 2].min(), points[:, 2].max()
                        near = np.flatnonzero(np.abs(points[:, 2] - (low + height_fraction * (high - low))) < 0.01)
                        index = int(near[np.argmin(side * points[near, 1])])
                        motion = np.array([0.0, side, vertical])
                        row = {"episode": i, "box_size_m": [round(x, 3) for x in drawn[i].obj.size],
                               "flip_deg": round(float(np.degrees(drawn[i].flip_rad))), "leg": leg, "side": side,
                               "vertical": vertical, "height_fraction": height_fraction}
                        if not env.reachable_actions(leg, np.array([index]), motion[None])[0]:
                            print(json.dumps(row | {"unreachable": True}), flush=True)
                            continue
                        start = env.scene.object_pose()
                        action = pcpolicy.Action(leg=leg, point_index=index, motion=motion)
                        _, _, _, _, info = env.step(pcpolicy.spaces.encode_action(action, env.config.legs))
                        end = env.scene.object_pose()
                        tilt = np.degrees(np.arccos(np.clip((start[:3, :3].T @ end[:3, :3])[2, 2], -1.0, 1.0)))
                        print(json.dumps(row | {"unreachable": False, "tilt_deg": round(float(tilt), 1),
                                                "mean_flow_m": round(info["mean_flow_m"], 3)}), flush=True)
    env.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

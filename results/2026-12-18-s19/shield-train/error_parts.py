"""Probe: what the remaining error of the shielded pushes is made of. After every step of episodes 0..N-1 (seed 0,
box-flip-push, proxy, crouch 5 cm, tip shield, closer-first as closer_first.py), the object's error to its goal in
the robot's start frame: along x (object minus goal, cm; > 0 = pushed past), along y (cm), the turn about the
vertical (deg), and the mean flow (cm).

    CHECKPOINT=runs/shield/policies/policy_0003000.pt python results/2026-12-18-s19/shield-train/error_parts.py 40
"""
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.argv, n = sys.argv[:1] + ["0"], int(sys.argv[1])  # closer_first runs 0 episodes on import
from closer_first import env, policy  # noqa: E402

import pcpolicy  # noqa: E402
from legmanip.evaluate import reset_seed  # noqa: E402
from legmanip.tasks import episodes  # noqa: E402

for i, episode in enumerate(episodes(env.task, n, 0)):
    obs, info = env.reset(seed=reset_seed(0, i), options={"episode": episode})
    done, rows = info["is_success"], []
    while not done:
        obs, _, term, trunc, info = env.step(pcpolicy.spaces.encode_action(
            policy.act(pcpolicy.Observation.from_dict(obs)), env.config.legs))
        done = term or trunc or info["fell"]
        pose, goal = env.scene.object_pose(), env.scene.goal_pose
        dx, dy = (pose[:2, 3] - goal[:2, 3]) * 100
        relative = goal[:3, :3].T @ pose[:3, :3]
        turn = np.degrees(np.arctan2(relative[1, 0] - relative[0, 1], relative[0, 0] + relative[1, 1]))
        rows.append([round(dx, 1), round(dy, 1), round(float(turn), 0), round(100 * info["mean_flow_m"], 1)])
    print(json.dumps({"episode": i, "success": bool(info["is_success"]), "x_y_turn_flow": rows}), flush=True)

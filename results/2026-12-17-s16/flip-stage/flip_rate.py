"""How often a start phase brings the goal face up: box-flip-push, proxy, MuJoCo, episodes 0..N-1 of seed 0.

    python results/2026-12-17-s16/flip-stage/flip_rate.py planning-flip|policy-flip N [CHECKPOINT]
"""
import json
import sys

import numpy as np

from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import reset_seed
from legmanip.flow import residual_tilt_deg
from legmanip.tasks import episodes

phase, n = sys.argv[1], int(sys.argv[2])
checkpoint = sys.argv[3] if len(sys.argv) > 3 else ""
env = LegManipEnv(EnvConfig(task="box-flip-push", fidelity="proxy", legs=("FL", "FR"), start_phase=phase,
                            start_checkpoint=checkpoint))
ok = 0
for i, episode in enumerate(episodes(env.task, n, 0)):
    obs, info = env.reset(seed=reset_seed(0, i), options={"episode": episode})
    ok += info["start_phase_ok"]
    pose, start = env.scene.object_pose(), env.scene.start_pose
    print(json.dumps({"episode": i, "ok": info["start_phase_ok"], "steps": info["steps"],
                      "unreachable": info["start_unreachable"],
                      "tilt_left_deg": round(residual_tilt_deg(obs["object_points"], obs["goal_flow"]), 1),
                      "flow_cm": round(100 * info["mean_flow_m"], 1),
                      "moved_cm": round(100 * float(np.linalg.norm(pose[:2, 3] - start[:2, 3])), 1)}), flush=True)
print(json.dumps({"phase": phase, "checkpoint": checkpoint or None, "episodes": n, "flip_up": ok}))

"""Probe: a scripted low push after the planner's flip (box-flip-push, proxy, MuJoCo, episodes 0..N-1 of seed 0).

Each step: contact on the back of the object relative to the goal direction (the mean goal flow, horizontal), at
height H above its lowest point (default 3 cm; the foot is a 2.3 cm sphere), nearest the line through the cloud's
centre along that direction; motion = the direction, horizontal, with magnitude min(1, GAIN * distance / scale).
Straight approach (approach_clearance 0) for the pushes; the flip is the start phase (planner, the task's clearance).

    python results/2026-12-17-s16/postflip/low_push.py N [H_M] [GAIN]
"""
import json
import sys

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import reset_seed
from legmanip.tasks import episodes

n = int(sys.argv[1])
height = float(sys.argv[2]) if len(sys.argv) > 2 else 0.03
gain = float(sys.argv[3]) if len(sys.argv) > 3 else 1.0
env = LegManipEnv(EnvConfig(task="box-flip-push", fidelity="proxy", legs=("FL", "FR"), start_phase="planning-flip",
                            executor_overrides=(("approach_clearance_m", 0.0),)))
scale = env.executor_config.motion_scale_m


def act(obs: pcpolicy.Observation) -> pcpolicy.Action:
    pts, flow = obs.object_points.astype(np.float64), obs.goal_flow.astype(np.float64)
    move = flow.mean(0)
    move[2] = 0.0
    distance = float(np.linalg.norm(move))
    direction = move / max(distance, 1e-9)
    side = np.array([-direction[1], direction[0], 0.0])
    ground = pts[:, 2].min()
    band = np.flatnonzero(np.abs(pts[:, 2] - (ground + height)) < 0.008)
    if len(band) < 3:
        band = np.arange(len(pts))
    along = (pts[band] - pts.mean(0)) @ direction
    back = band[along <= along.min() + 0.01]
    across = np.abs((pts[back] - pts.mean(0)) @ side)
    index = int(back[np.argmin(across)])
    motion = direction * min(1.0, gain * distance / scale)
    leg = "FL" if pts[index, 1] >= 0.0 else "FR"
    return pcpolicy.Action(leg=leg, point_index=index, motion=motion)


wins = flips = 0
for i, episode in enumerate(episodes(env.task, n, 0)):
    obs, info = env.reset(seed=reset_seed(0, i), options={"episode": episode})
    flips += info["start_phase_ok"]
    done, flows = info["is_success"], [round(100 * info["mean_flow_m"], 1)]
    unreachable = 0
    while not done:
        obs, _, term, trunc, info = env.step(pcpolicy.spaces.encode_action(act(pcpolicy.Observation.from_dict(obs)),
                                                                          env.config.legs))
        flows.append(round(100 * info["mean_flow_m"], 1))
        unreachable += info["unreachable"]
        done = term or trunc
    wins += info["is_success"]
    print(json.dumps({"episode": i, "flip_ok": info["start_phase_ok"], "success": info["is_success"],
                      "flow_cm": flows, "unreachable": unreachable}), flush=True)
print(json.dumps({"episodes": n, "height_m": height, "gain": gain, "flips": flips, "successes": wins}))

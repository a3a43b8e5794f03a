"""Per-step record of a push policy after the planner's flip: contact (height above the ground, offset from the
cloud's centre along and across the push), motion, flow before/after, box travel and turn.

    python results/2026-12-17-s16/postflip/steps.py CHECKPOINT EPISODES...
"""
import json
import sys

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import make_policy, reset_seed, with_reach_filter
from legmanip.tasks import episodes

sys.path.insert(0, "tools")
from push_motion import tilt_and_turn_deg  # noqa: E402

checkpoint, wanted = sys.argv[1], [int(a) for a in sys.argv[2:]]
env = LegManipEnv(EnvConfig(task="box-flip-push", fidelity="proxy", legs=("FL", "FR"), start_phase="planning-flip",
                            executor_overrides=(("approach_clearance_m", 0.0),)))
policy = with_reach_filter(make_policy("ours", "box-flip-push", checkpoint, 0, env.executor_config.motion_scale_m),
                           "ours", env, enabled=True)
drawn = episodes(env.task, max(wanted) + 1, 0)
for i in wanted:
    obs, info = env.reset(seed=reset_seed(0, i), options={"episode": drawn[i]})
    print(json.dumps({"episode": i, "box_cm": [round(100 * s, 1) for s in drawn[i].obj.size],
                      "start_phase_ok": info["start_phase_ok"], "flow_cm": round(100 * info["mean_flow_m"], 1)}))
    done = False
    while not done:
        o = pcpolicy.Observation.from_dict(obs)
        before = env.scene.object_pose().copy()
        flow0 = info["mean_flow_m"]
        action = policy.act(o)
        pts = o.object_points
        c = pts[action.point_index]
        centre = pts.mean(0)
        obs, _, term, trunc, info = env.step(pcpolicy.spaces.encode_action(action, env.config.legs))
        done = term or trunc
        tilt, turn = tilt_and_turn_deg(before, env.scene.object_pose())
        m = np.asarray(action.motion)
        print(json.dumps({"leg": action.leg, "contact_h_cm": round(100 * float(c[2] - pts[:, 2].min()), 1),
                          "contact_minus_centre_cm": [round(100 * float(v), 1) for v in (c - centre)[:2]],
                          "goal_dir_xy": [round(float(v), 2) for v in o.goal_flow.mean(0)[:2] / max(1e-9, np.linalg.norm(o.goal_flow.mean(0)[:2]))],
                          "motion": [round(float(v), 2) for v in m], "unreachable": info["unreachable"],
                          "flow_cm": [round(100 * flow0, 1), round(100 * info["mean_flow_m"], 1)],
                          "travel_cm": round(100 * float(np.linalg.norm(env.scene.object_pose()[:2, 3] - before[:2, 3])), 1),
                          "tilt": round(tilt, 1), "turn": round(turn, 1)}), flush=True)

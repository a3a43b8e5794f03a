"""Probe: where the bundled box-flip-push policy loses its episodes: the residual tilt (flow.residual_tilt_deg)
after every step, so the flip stage and the push stage can be told apart (MuJoCo, seed 0 episodes, as
`legmanip eval` draws them; reachability filter on).

    FIDELITY=proxy CROUCH=0.05 SHIELD=0.035 python results/2026-12-17-s17/crouch/flip_stage_ours.py N

SHIELD (m, default off): wrap the policy in legmanip.tip_shield.TipShield with this contact height.
"""
import json
import os
import sys

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import make_policy, reset_seed, with_reach_filter
from legmanip.flow import residual_tilt_deg
from legmanip.tasks import episodes

n = int(sys.argv[1])
fidelity, crouch = os.environ.get("FIDELITY", "proxy"), float(os.environ.get("CROUCH", "0"))
env = LegManipEnv(EnvConfig(task="box-flip-push", fidelity=fidelity, legs=("FL", "FR"),
                            executor_overrides=(("reach_crouch_m", crouch),)))
policy = make_policy("ours", "box-flip-push", None, 0, env.executor_config.motion_scale_m)
if os.environ.get("SHIELD"):
    from legmanip.tip_shield import TipShield

    policy = TipShield(policy, max_contact_height_m=float(os.environ["SHIELD"]))
policy = with_reach_filter(policy, "ours", env, True)
for i, episode in enumerate(episodes(env.task, n, 0)):
    obs, info = env.reset(seed=reset_seed(0, i), options={"episode": episode})
    tilts, flows, unreachable, done = [], [], 0, info["is_success"]
    while not done:
        obs, _, term, trunc, info = env.step(pcpolicy.spaces.encode_action(
            policy.act(pcpolicy.Observation.from_dict(obs)), env.config.legs))
        tilts.append(round(residual_tilt_deg(obs["object_points"], obs["goal_flow"]), 0))
        flows.append(round(100 * info["mean_flow_m"], 1))
        unreachable += int(info["unreachable"])
        done = term or trunc or info["fell"]
    print(json.dumps({"episode": i, "success": bool(info["is_success"]), "tilt_deg": tilts, "flow_cm": flows,
                      "unreachable": unreachable, "fell": bool(info["fell"])}), flush=True)

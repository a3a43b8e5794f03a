"""Probe: how repeatable is a flip push's outcome? At the first state of box-flip-push episodes (box unflipped; seed
SEED, the eval's episodes), each of the bundled flip policy's candidates (lookahead_candidates) is run in a snapshot
as proposed and JITTERS more times with its push scaled by N(1, 0.03) and turned by N(0, 2 deg) in xy. Prints one
JSON line per candidate: flow and goal tilt after each run.

Usage: python jitter_outcomes.py SEED FIRST LAST JITTERS
"""
import json
import sys

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import acting_stack, bundled_acting_settings, bundled_checkpoint, make_policy
from legmanip.lookahead import goal_tilt_of, lookahead_candidates
from legmanip.tasks import episodes as episodes_of
from legmanip.evaluate import reset_to_episode

seed, first, last, jitters = (int(a) for a in sys.argv[1:5])
task = "box-flip-push"
checkpoint = bundled_checkpoint(task, "ours")
overrides, shield = bundled_acting_settings(checkpoint)
env = LegManipEnv(EnvConfig(task=task, fidelity="full", legs=("FL", "FR"), executor_overrides=overrides))
policy = make_policy("ours", task, checkpoint, seed, env.executor_config.motion_scale_m)
proposer = acting_stack(policy, "ours", env, tip_shield=shield, reach_filter=False).policy
drawn = episodes_of(env.task, last + 1, seed, object_names=env._object_names())
rng = np.random.default_rng(seed)
for i in range(first, last + 1):
    reset_to_episode(env, seed, i, drawn)
    for k, candidate in enumerate(lookahead_candidates(env, proposer)):
        runs = []
        for j in range(jitters + 1):
            motion = np.array(candidate.motion, dtype=float)
            if j:
                angle = np.radians(rng.normal(0.0, 2.0))
                c, s = np.cos(angle), np.sin(angle)
                motion[:2] = [c * motion[0] - s * motion[1], s * motion[0] + c * motion[1]]
                motion = np.clip(motion * rng.normal(1.0, 0.03), -1.0, 1.0)
            twin = env.snapshot()
            *_, info = twin.step(pcpolicy.spaces.encode_action(
                pcpolicy.Action(leg=candidate.leg, point_index=candidate.point_index, motion=motion), env.config.legs))
            runs.append({"flow_cm": round(100 * info["mean_flow_m"], 2), "tilt_deg": round(goal_tilt_of(twin), 1),
                         "unreachable": bool(info["unreachable"]), "fell": bool(info["fell"])})
            twin.close()
        print(json.dumps({"seed": seed, "episode": i, "candidate": k, "runs": runs}), flush=True)
env.close()

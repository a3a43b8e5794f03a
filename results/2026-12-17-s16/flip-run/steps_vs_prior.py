"""Per-step record of a flip policy against the low-push prior at the same observation (box-flip-push, proxy, seed 0).

    python results/2026-12-17-s16/flip-run/steps_vs_prior.py CHECKPOINT EPISODES...

Each line: episode, residual tilt before the step, the policy's leg, contact minus the cloud centre (cm) and motion, the
prior's, then the mean flow after the step and whether it was unreachable.
"""
import sys

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import make_policy, reset_seed, with_reach_filter
from legmanip.flow import residual_tilt_deg
from legmanip.tasks import episodes

ckpt = sys.argv[1]; wanted=[int(a) for a in sys.argv[2:]]
env = LegManipEnv(EnvConfig(task="box-flip-push", fidelity="proxy", legs=("FL", "FR")))
policy = with_reach_filter(make_policy("ours", "box-flip-push", ckpt, 0, 0.12), "ours", env, enabled=True)
prior = pcpolicy.PlanningPolicy(legs=("FL","FR"), motion_scale=0.12, contact_height=0.03, push_down=0.0, flip_lift=0.55)
drawn = episodes(env.task, max(wanted)+1, 0)
for i in wanted:
    obs, info = env.reset(seed=reset_seed(0, i), options={"episode": drawn[i]})
    done=False
    while not done:
        o = pcpolicy.Observation.from_dict(obs)
        tilt = residual_tilt_deg(o.object_points, o.goal_flow)
        a = policy.act(o); p = prior.act(o)
        pts=o.object_points; c=pts[a.point_index]; cp=pts[p.point_index]
        obs, _, term, trunc, info = env.step(pcpolicy.spaces.encode_action(a, env.config.legs))
        done = term or trunc
        print(i, 'tilt', round(tilt), 'pol', a.leg, np.round(100*(c-pts.mean(0)),1), np.round(a.motion,2), '| prior', p.leg, np.round(100*(cp-pts.mean(0)),1), np.round(p.motion,2), '| flow', round(100*info['mean_flow_m'],1), 'unr', info['unreachable'])

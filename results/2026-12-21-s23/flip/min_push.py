"""Probe: a shortest push for the flip policy's pushes after the flip. Near its goal the bundled flip policy commands
level pushes of 0.1-0.4 cm, which under the 2.3 cm contact standoff never reach the box (stall_trace_flip_full.jsonl).
Here, once the goal face is up (the tip shield's test), every actor motion whose level part is shorter than MIN_CM is
stretched along itself to MIN_CM before the critic scores it (a motion with no level part is left to the shield).
Acts as legmanip eval with the bundled flip policy's acts_with (tip shield, crouch, standoff), behind the
reachability filter; MuJoCo, FIDELITY (default full), episodes 0..N-1 of SEED (default 1).

    MIN_CM=2 SEED=1 python results/2026-12-21-s23/flip/min_push.py 40
"""
import json
import os
import sys

import torch

from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import (
    acting_stack,
    bundled_acting_settings,
    bundled_checkpoint,
    make_policy,
    run_episodes,
    summarise,
)

TASK = "box-flip-push"
fidelity, seed, n = os.environ.get("FIDELITY", "full"), int(os.environ.get("SEED", "1")), int(sys.argv[1])
min_cm = float(os.environ["MIN_CM"])
executor, tip_shield = bundled_acting_settings(bundled_checkpoint(TASK, "ours"))
env = LegManipEnv(EnvConfig(task=TASK, fidelity=fidelity, legs=("FL", "FR"), executor_overrides=executor))
stack = acting_stack(make_policy("ours", TASK, None, 0, env.executor_config.motion_scale_m), "ours", env,
                     tip_shield=tip_shield, reach_filter=True)
shield = stack.shield.constraint
shortest = min_cm / 100 / env.executor_config.motion_scale_m


def stretched(observations, motion, base=shield.__call__):
    shielded, allowed = base(observations, motion)
    horizontal = shielded[..., :2]
    length = torch.linalg.norm(horizontal, dim=-1, keepdim=True)
    scale = torch.where((length > 1e-6) & (length < shortest), shortest / length.clamp_min(1e-6),
                        torch.ones_like(length))
    up = shield.last_face_up.to(motion.device)[:, None, None, None]
    out = torch.where(up, torch.cat([horizontal * scale, shielded[..., 2:]], dim=-1), shielded)
    return out.clamp(-1.0, 1.0), allowed


stack.shield.policy.map_constraint = stretched
outcomes = run_episodes(env, stack.policy, n, seed)
result = summarise(outcomes, task=TASK, method="ours+min-push", sim="mujoco", fidelity=fidelity, seed=seed,
                   executor_overrides=dict(executor), tip_shield=shield.settings() | stack.shield.stats())
result["min_push_cm"] = min_cm
result["reach_filter_stats"] = stack.policy.stats()
print(json.dumps(result))

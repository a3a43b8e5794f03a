"""Probe (upper bound for walking closer within a step): when no allowed pair is reachable, set the standing robot
ahead (tools/flip_trace.step_closer: heading and lateral offset kept, the object back at the task's nominal
0.3 m) and choose again, in the same step, instead of spending the step as unreachable. Session 18's step-closer
moved only after an unreachable step. box-flip-push, proxy, crouch 5 cm, under the tip shield (NOSHIELD=1: off),
reachability filter over every allowed pair; episodes 0..N-1 of seed 0. STANDOFF=M: ExecutorConfig.contact_standoff_m.

    CHECKPOINT=runs/shield/policies/policy_0003000.pt python results/2026-12-18-s19/shield-train/closer_first.py 40
"""
import json
import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "tools"))

from flip_trace import CloserFirst, trace_episode  # noqa: E402

from legmanip.env import EnvConfig, LegManipEnv  # noqa: E402
from legmanip.evaluate import make_policy  # noqa: E402
from legmanip.reach_filter import ReachabilityFilter  # noqa: E402
from legmanip.tasks import episodes  # noqa: E402
from legmanip.tip_shield import TipShield  # noqa: E402

n = int(sys.argv[1])
env = LegManipEnv(EnvConfig(task="box-flip-push", fidelity="proxy", legs=("FL", "FR"),
                            executor_overrides=(("reach_crouch_m", 0.05),
                                                ("contact_standoff_m", float(os.environ.get("STANDOFF", "0"))))))
policy = make_policy("ours", "box-flip-push", os.environ.get("CHECKPOINT") or None, 0, env.executor_config.motion_scale_m)
if not os.environ.get("NOSHIELD"):
    policy = TipShield(policy)
    if os.environ.get("FLOW"):  # FLOW=1: with the goal face up, push along the goal flow's level part by its length
        import torch
        shield = policy

        def flow_motion(observations, motion, base=shield.constraint.__call__):
            shielded, allowed = base(observations, motion)
            up = shield.constraint.last_face_up.to(motion.device)
            flow = observations["goal_flow"].clone()
            flow[..., 2] = 0.0
            level = (flow / env.executor_config.motion_scale_m).clamp(-1.0, 1.0)[:, :, None, :].expand_as(motion)
            return torch.where(up[:, None, None, None], level, shielded), allowed

        shield.policy.map_constraint = flow_motion
policy = CloserFirst(ReachabilityFilter(policy, env, max_candidates=100_000), env)
successes = unreachable = 0
for i, episode in enumerate(episodes(env.task, n, 0)):
    trace = trace_episode(env, policy, i, episode)
    successes += trace["success"]
    unreachable += trace["unreachable"]
    print(json.dumps(trace), flush=True)
print(json.dumps({"summary": {"success": successes, "episodes": n, "unreachable_steps": unreachable,
                              "moves": len(policy.moves), "moves_refused_lost_sight": policy.lost, "median_move_cm": sorted(policy.moves)[len(policy.moves) // 2] if policy.moves else None},
                  "checkpoint": os.environ.get("CHECKPOINT"), "shield": not os.environ.get("NOSHIELD"),
                  "flow_motions": bool(os.environ.get("FLOW")), "standoff_m": float(os.environ.get("STANDOFF", "0"))}))

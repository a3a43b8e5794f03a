"""Probe: where a box-flip-push policy acting under the tip shield loses its episodes (session 17's stage probe,
with a checkpoint). Residual tilt and mean flow after every step of episodes 0..N-1 of seed 0, MuJoCo, proxy,
crouch 5 cm, reachability filter on, as `legmanip eval --tip-shield` runs them; then one summary line.

    CHECKPOINT=runs/shield/policies/policy_0006000.pt python results/2026-12-18-s19/shield-train/stage_probe.py N

CHECKPOINT (default: the shipped flip policy); NOSHIELD=1 acts without the shield.
"""
import json
import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "tools"))

from flip_trace import trace_episode  # noqa: E402

from legmanip.env import EnvConfig, LegManipEnv  # noqa: E402
from legmanip.evaluate import make_policy, with_reach_filter  # noqa: E402
from legmanip.tasks import episodes  # noqa: E402
from legmanip.tip_shield import TipShield  # noqa: E402

n = int(sys.argv[1])
env = LegManipEnv(EnvConfig(task="box-flip-push", fidelity="proxy", legs=("FL", "FR"),
                            executor_overrides=(("reach_crouch_m", 0.05),)))
policy = make_policy("ours", "box-flip-push", os.environ.get("CHECKPOINT") or None, 0,
                     env.executor_config.motion_scale_m)
if not os.environ.get("NOSHIELD"):
    policy = TipShield(policy)
policy = with_reach_filter(policy, "ours", env, True)
counts = {"success": 0, "never_up": 0, "tipped_back": 0, "up_but_short": 0, "unreachable_steps": 0}
for i, episode in enumerate(episodes(env.task, n, 0)):
    trace = trace_episode(env, policy, i, episode)
    print(json.dumps(trace), flush=True)
    tilts = trace["tilt_deg"]
    counts["unreachable_steps"] += trace["unreachable"]
    if trace["success"]:
        counts["success"] += 1
    elif not any(t <= 30 for t in tilts):
        counts["never_up"] += 1
    elif tilts[-1] > 30:
        counts["tipped_back"] += 1
    else:
        counts["up_but_short"] += 1
print(json.dumps({"summary": counts, "checkpoint": os.environ.get("CHECKPOINT"), "shield": not os.environ.get("NOSHIELD")}))

"""Probe: how the bundled flip policy's episodes go at full fidelity (its acts_with: tip shield, 5 cm reach crouch,
2.3 cm standoff; behind the reachability filter, as legmanip eval runs it). Episodes 0..N-1 of seed 0. Per episode:
the residual tilt (deg) and mean flow (cm) after every step (tools/flip_trace.trace_episode), the unreachable steps,
and the box's size; then a summary: episodes whose goal face never came up (tilt above 30 deg throughout), came up and
stayed up, came up and went over again.

    python results/2026-12-21-s23/flip/flip_stages.py 40
"""
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "tools"))

from flip_trace import trace_episode  # noqa: E402

from legmanip.env import EnvConfig, LegManipEnv  # noqa: E402
from legmanip.evaluate import acting_stack, bundled_acting_settings, bundled_checkpoint, make_policy  # noqa: E402
from legmanip.tasks import episodes  # noqa: E402

TASK, UP_DEG = "box-flip-push", 30.0
n = int(sys.argv[1])
executor, tip_shield = bundled_acting_settings(bundled_checkpoint(TASK, "ours"))
env = LegManipEnv(EnvConfig(task=TASK, fidelity="full", legs=("FL", "FR"), executor_overrides=executor))
stack = acting_stack(make_policy("ours", TASK, None, 0, env.executor_config.motion_scale_m), "ours", env,
                     tip_shield=tip_shield, reach_filter=True)
counts = {"never_up": 0, "up_stayed": 0, "up_then_over": 0}
wins = dict.fromkeys(counts, 0)
for i, episode in enumerate(episodes(env.task, n, 0)):
    trace = trace_episode(env, stack.policy, i, episode)
    tilts = trace["tilt_deg"]
    up = [t <= UP_DEG for t in tilts]
    stage = "never_up" if not any(up) else "up_stayed" if all(up[up.index(True):]) else "up_then_over"
    trace |= {"stage": stage, "size_cm": [round(100 * s, 1) for s in episode.obj.size],
              "flip_rad": round(float(episode.flip_rad), 3) if hasattr(episode, "flip_rad") else None}
    counts[stage] += 1
    wins[stage] += trace["success"]
    print(json.dumps(trace), flush=True)
print(json.dumps({"summary": {"episodes": n, "stages": counts, "successes_by_stage": wins,
                              "success": sum(wins.values())}, "acts_with": {"executor": dict(executor),
                                                                             "tip_shield": tip_shield}}))

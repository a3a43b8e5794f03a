"""Probe: the shipped flip policy flips (the env's policy-flip start phase, as `legmanip eval --start-phase
policy-flip` runs it), then the scripted low push (legmanip train's `low-push` prior: the planner pushing
horizontally 3 cm above the object's lowest point) does the pushing. A bound on what a learned push stage could do
after this flip. Proxy, MuJoCo, crouch 5 cm, episodes 0..N-1 of seed 0 (not redrawn).

    [MODE=closer] python results/2026-12-17-s18/scripted-push/probe.py N

MODE=closer: after an unreachable step, set the standing robot straight ahead to the nominal distance, as
results/2026-12-17-s18/step-closer/probe.py does (an upper bound for walking closer).
"""

import json
import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "tools"))

from flip_trace import step_closer, trace_episode  # noqa: E402

from legmanip.env import EnvConfig, LegManipEnv  # noqa: E402
from legmanip.evaluate import bundled_checkpoint  # noqa: E402
from legmanip.tasks import episodes  # noqa: E402
from legmanip.train import make_prior  # noqa: E402

n, mode = int(sys.argv[1]), os.environ.get("MODE", "none")
env = LegManipEnv(EnvConfig(task="box-flip-push", fidelity="proxy", legs=("FL", "FR"),
                            executor_overrides=(("reach_crouch_m", 0.05),), start_phase="policy-flip",
                            start_checkpoint=str(bundled_checkpoint("box-flip-push", "ours"))))
policy = make_prior("low-push", "box-flip-push", env.config.legs, None, 0, env.executor_config.motion_scale_m)
wins = 0
for i, episode in enumerate(episodes(env.task, n, 0)):
    row = trace_episode(env, policy, i, episode,
                        after_step=lambda info: bool(info["unreachable"] and mode == "closer" and step_closer(env)))
    wins += row["success"]
    print(json.dumps(row), flush=True)
print(json.dumps({"summary": True, "success": wins, "episodes": n}))

"""Probe: where the bundled box-flip-push policy loses its episodes: the residual tilt (flow.residual_tilt_deg)
after every step, so the flip stage and the push stage can be told apart (MuJoCo, seed 0 episodes, as
`legmanip eval` draws them; reachability filter on).

    FIDELITY=proxy CROUCH=0.05 SHIELD=0.035 python results/2026-12-17-s17/crouch/flip_stage_ours.py N

SHIELD (m, default off): wrap the policy in legmanip.tip_shield.TipShield with this contact height.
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
    print(json.dumps(trace_episode(env, policy, i, episode)), flush=True)

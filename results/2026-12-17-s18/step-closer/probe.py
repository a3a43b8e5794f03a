"""Upper-bound probe for an approach step in box-flip-push: after a step the controller reports unreachable, set the
standing robot straight ahead along its heading (lateral offset and heading kept) until the object is back at the
task's nominal distance ahead (TaskConfig.object_xy[0]), as a walk closer would; the unreachable step still counts.
Proxy, MuJoCo, the shipped flip policy behind the reachability filter, episodes 0..N-1 of seed 0.

    CROUCH=0.05 MODE=closer|none [SHIELD=0.035] python results/2026-12-17-s18/step-closer/probe.py N

SHIELD (m): wrap the policy in legmanip.tip_shield.TipShield with this contact height.
"""

import json
import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "tools"))

from flip_trace import step_closer, trace_episode  # noqa: E402

from legmanip.env import EnvConfig, LegManipEnv  # noqa: E402
from legmanip.evaluate import make_policy, with_reach_filter  # noqa: E402
from legmanip.tasks import episodes  # noqa: E402

n, mode, crouch = int(sys.argv[1]), os.environ.get("MODE", "closer"), float(os.environ.get("CROUCH", "0"))
env = LegManipEnv(EnvConfig(task="box-flip-push", fidelity="proxy", legs=("FL", "FR"),
                            executor_overrides=(("reach_crouch_m", crouch),)))
policy = make_policy("ours", "box-flip-push", None, 0, env.executor_config.motion_scale_m)
if os.environ.get("SHIELD"):
    from legmanip.tip_shield import TipShield

    policy = TipShield(policy, max_contact_height_m=float(os.environ["SHIELD"]))
policy = with_reach_filter(policy, "ours", env, True)


def closer_after_unreachable(moves: list):
    """An after_step for trace_episode: steps closer after an unreachable step, noting each move (cm) in moves."""
    def after(info) -> bool:
        moved = step_closer(env) if info["unreachable"] and mode == "closer" else 0.0
        if moved:
            moves.append(round(100 * moved, 1))
        return bool(moved)
    return after


for i, episode in enumerate(episodes(env.task, n, 0)):
    moves: list[float] = []
    row = trace_episode(env, policy, i, episode, after_step=closer_after_unreachable(moves))
    print(json.dumps(row | {"moves_cm": moves}), flush=True)

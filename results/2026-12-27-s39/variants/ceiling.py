"""Probe: does a wider candidate set raise the privileged flip ceiling? `legmanip lookahead` as it is, with
lookahead_candidates' set widened by motion variants of the policy's pick: its push 1.5 times as long, turned by
+-25 degrees in xy, and 0.25 (of the motion scale) lower or higher; clipped to [-1, 1]. VARIANTS=0 runs it unwidened.

    python results/2026-12-27-s39/variants/ceiling.py --task box-flip-push --flip-penalty 0.10 --seed 1 --out F.json
"""
import os
import sys

import numpy as np

import pcpolicy
from legmanip import lookahead

plain = lookahead.lookahead_candidates


def variants(action: pcpolicy.Action) -> list[pcpolicy.Action]:
    motion = np.asarray(action.motion, dtype=float)
    out = [1.5 * motion]
    for turn in np.radians([25.0, -25.0]):
        c, s = np.cos(turn), np.sin(turn)
        out.append(np.array([c * motion[0] - s * motion[1], s * motion[0] + c * motion[1], motion[2]]))
    out += [motion + [0.0, 0.0, -0.25], motion + [0.0, 0.0, 0.25]]
    return [pcpolicy.Action(leg=action.leg, point_index=action.point_index, motion=np.clip(m, -1.0, 1.0)) for m in out]


def widened(env, ranker, **kwargs):
    candidates = plain(env, ranker, **kwargs)
    if len(candidates) == 1:  # nothing reachable: the filter's fallback alone
        return candidates
    return candidates + variants(candidates[0])


if os.environ.get("VARIANTS", "1") == "1":
    lookahead.lookahead_candidates = widened
sys.exit(lookahead.main(sys.argv[1:]))

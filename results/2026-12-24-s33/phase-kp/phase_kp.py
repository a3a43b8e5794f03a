"""Probe: `legmanip eval` where the pushing foot is stiffer once a flip's goal face is up.

Session 32: at full fidelity and the flip task's ground friction (1.0), a level push high on a box's back face
moves it about 1 cm whatever its length at 450 N/m, and about as commanded at 900 N/m; yet the bundled flip policy
acting at 900 N/m throughout wins no more (19 against 19 on seed 1, with 2 falls). Here the flip itself keeps the
paper's 450 N/m and only the steps taken with the goal face up (the goal tilt of the observation at most TILT_DEG,
the tip shield's test) push at STIFF_KP N/m: the env's executor is swapped per step for one that differs only in
`manipulation_kp_n_per_m` (the full executor carries it onto the scene's controller for each primitive).
Usage: [STIFF_KP=900] [TILT_DEG=30] python phase_kp.py eval --task box-flip-push ... (legmanip's arguments)
"""
import dataclasses
import os
import sys

import pcpolicy
from legmanip.env import LegManipEnv
from legmanip.executor import make_executor

STIFF_KP = float(os.environ.get("STIFF_KP", "900"))
TILT_DEG = float(os.environ.get("TILT_DEG", "30"))
counts = {"steps": 0, "stiff": 0}

_reset, _step = LegManipEnv.reset, LegManipEnv.step


def reset(self, *args, **kwargs):
    obs, info = _reset(self, *args, **kwargs)
    self._probe_obs = obs
    return obs, info


def step(self, action):
    if not hasattr(self, "_probe_soft"):
        self._probe_soft = self.executor
        self._probe_stiff = make_executor(self.config.fidelity, dataclasses.replace(
            self.executor_config, manipulation_kp_n_per_m=STIFF_KP))
    face_up = pcpolicy.goal_tilt_deg(self._probe_obs["object_points"], self._probe_obs["goal_flow"]) <= TILT_DEG
    self.executor = self._probe_stiff if face_up else self._probe_soft
    counts["steps"] += 1
    counts["stiff"] += int(face_up)
    try:
        result = _step(self, action)
    finally:
        self.executor = self._probe_soft  # reach tests and the next reset see the task's executor
    self._probe_obs = result[0]
    return result


LegManipEnv.reset, LegManipEnv.step = reset, step

if __name__ == "__main__":
    from legmanip.cli import main
    code = main(sys.argv[1:])
    print(f"phase stiffness {STIFF_KP} N/m at goal tilt <= {TILT_DEG} deg: {counts}", file=sys.stderr)
    sys.exit(code)

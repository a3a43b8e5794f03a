"""Screen: pushes that stop at the ground. `legmanip eval` as it is, with legctl's LocoManipController cutting the
downward part of each push so that its end keeps the foot centre at least `foot_radius` (the standing height) above
the ground (z = 0, world frame); the motion's horizontal part is kept. The left-leg policy's pushes end 9-12 cm
below the ground (falls/probe_left_right_seed0.log), so the impedance law presses the foot into the floor.

    python results/2026-12-29-s41/ground/ground_clamp.py --task box-push-random --method ours-left-leg \
        --lateral-offset -0.2 -0.1 --seed 0 --episodes 40 --json --out F.json
"""
import sys

import numpy as np
from legctl import controller
from legmanip import evaluate

begin = controller.LocoManipController._begin_manipulation
CLAMPED = {"pushes": 0, "clamped": 0}


def ground_clamped(self, state, leg, contact_b, motion_b):
    if motion_b is not None:
        floor = self.config.foot_radius
        contact_w = controller._approach_points_world(state, contact_b, motion_b, self.config.precontact_offset)[-1]
        motion_w = state.rotation @ np.asarray(motion_b, dtype=float)
        # From a contact below the standing height, no further descent; from one above, down to it.
        lowest_dz = min(0.0, floor - contact_w[2])
        CLAMPED["pushes"] += 1
        if motion_w[2] < lowest_dz:
            motion_w[2] = lowest_dz
            if np.linalg.norm(motion_w) > 1e-3:  # a push straight down would become no push: leave it
                motion_b = state.rotation.T @ motion_w
                CLAMPED["clamped"] += 1
    return begin(self, state, leg, contact_b, motion_b)


controller.LocoManipController._begin_manipulation = ground_clamped
rc = evaluate.main(sys.argv[1:])
print("GROUND_CLAMP", CLAMPED, file=sys.stderr)
sys.exit(rc)

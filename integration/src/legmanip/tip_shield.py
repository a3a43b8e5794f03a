"""Keeping a flipped box flipped: once the goal face is up, the learned policy ranks only low, level pushes.

In box-flip-push the bundled policy turns the goal face up at its first step in most episodes, then loses most
of the rest by tipping the box back over: its later pushes keep the flip's lift and land high on a box that now
stands on its narrow side (session 17: 15 of 22 lost proxy episodes ended tipped back). A box standing on its
side slides under a level push 2.5-4 cm up and tips under pushes from 5 cm (session 16's probes).

`TipShield` wraps a critic-map policy. While the goal still asks for a tilt (pcpolicy.goal_tilt_deg above
`tilt_deg`) it passes the policy's maps through. Once the goal face is up, it sets the actor's motions level
(no vertical part), lets the critic score those motions (`critic_map_at`), and ranks only object points at most
`max_contact_height_m` above the cloud's lowest point. The chosen action is still the critic's best.
"""

from __future__ import annotations

import numpy as np

import pcpolicy
from pcpolicy.policy import as_observation


class TipShield(pcpolicy.PointCloudPolicy):
    """A critic-map policy that, once the goal face is up, pushes only low and level.

    policy: a pcpolicy.Policy whose location is the critic's (not the random-location baseline); tilt_deg: the
    residual goal tilt (deg) under which the goal face counts as up; max_contact_height_m: how far above the
    object cloud's lowest point (m) a contact may be then.
    """

    def __init__(self, policy, *, tilt_deg: float = 30.0, max_contact_height_m: float = 0.035):
        if not isinstance(policy, pcpolicy.Policy) or policy.config.location_policy == "random":
            raise TypeError(f"TipShield needs a critic-map pcpolicy.Policy, got {type(policy).__name__}")
        if not (np.isfinite(tilt_deg) and 0.0 < tilt_deg < 90.0):
            raise ValueError(f"tilt_deg must be in (0, 90), got {tilt_deg}")
        if not (np.isfinite(max_contact_height_m) and max_contact_height_m > 0.0):
            raise ValueError(f"max_contact_height_m must be positive, got {max_contact_height_m}")
        self.policy = policy
        self.legs = policy.legs
        self.tilt_deg = float(tilt_deg)
        self.max_contact_height_m = float(max_contact_height_m)
        self.shielded = 0  # acts taken with the goal face up (low, level pushes only)
        self.acts = 0
        self.last_shielded = False  # whether the last scored_maps call shielded

    def scored_maps(self, observation: pcpolicy.Observation) -> tuple[np.ndarray, np.ndarray]:
        """Returns scores (N_o, L) and motions (N_o, L, 3): the policy's maps, or, with the goal face up, level
        motions scored by the critic with points above the contact height at -inf."""
        obs = as_observation(observation)
        self.last_shielded = pcpolicy.goal_tilt_deg(obs.object_points, obs.goal_flow) <= self.tilt_deg
        if not self.last_shielded:
            return self.policy.maps(obs)
        level = self.policy.actor_map(obs)  # the critic scores the level motions only: one pass of each network
        level[..., 2] = 0.0
        # a motion with only a vertical part has nothing left: push along the goal flow's horizontal part there
        flat = np.linalg.norm(level[..., :2], axis=-1) < 1e-3
        if flat.any():
            toward = obs.goal_flow[:, None, :2] / np.maximum(np.linalg.norm(obs.goal_flow[:, None, :2], axis=-1,
                                                                            keepdims=True), 1e-9)
            level[..., :2] = np.where(flat[..., None], 0.5 * np.broadcast_to(toward, level[..., :2].shape),
                                      level[..., :2])
        scores = self.policy.critic_map_at(obs, level).astype(np.float64)
        height = obs.object_points[:, 2] - obs.object_points[:, 2].min()
        scores[height > self.max_contact_height_m] = -np.inf
        return scores, level

    def act(self, observation) -> pcpolicy.Action:
        """The critic's best (point, leg) of the (shielded) maps and its motion."""
        obs = as_observation(observation)
        scores, motions = self.scored_maps(obs)
        self.acts += 1
        self.shielded += int(self.last_shielded)
        point, leg = np.unravel_index(int(np.argmax(scores)), scores.shape)
        return pcpolicy.Action(leg=self.legs[int(leg)], point_index=int(point), motion=motions[point, leg])

    def stats(self) -> dict:
        """Returns the counters: acts, and acts taken with the goal face up."""
        return {"acts": self.acts, "shielded": self.shielded}

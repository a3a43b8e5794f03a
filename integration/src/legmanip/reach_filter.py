"""Acting only where the leg can reach: the critic map's best (point, leg) that passes the controller's test.

A critic-map policy ranks every (object point, leg) pair; the controller then refuses contacts its leg
cannot reach after the COM shift, and the step is wasted. `ReachabilityFilter` walks the ranking from the
top and returns the first pair the controller would accept (the same test, `legctl.reachable_contacts`,
run on the env's current robot state), so a wasted step happens only when none of the top candidates is
reachable. Used at evaluation and in the demo; `--no-reach-filter` turns it off.
"""

from __future__ import annotations

import numpy as np

import pcpolicy
from pcpolicy.policy import as_observation


def scored_maps(policy, observation: pcpolicy.Observation) -> tuple[np.ndarray, np.ndarray]:
    """Returns a policy's scores (N_o, L) and motions (N_o, L, 3) per object point and leg.

    Supports pcpolicy.Policy (critic map at the actor map), pcpolicy.FlowPolicy (critic map at the goal
    flow) and wrappers with their own `scored_maps(observation)` (legmanip.tip_shield.TipShield; -inf marks
    pairs they rule out); other policies have no ranking to filter and raise TypeError.
    """
    own = getattr(policy, "scored_maps", None)
    if callable(own):
        return own(observation)
    if isinstance(policy, pcpolicy.FlowPolicy):
        motions = policy.flow_motions(observation)
        return policy.policy.critic_map_at(observation, motions), motions
    if isinstance(policy, pcpolicy.Policy) and policy.config.location_policy != "random":
        return policy.maps(observation)
    raise TypeError(f"{type(policy).__name__} does not rank (point, leg) pairs; nothing to filter")


def ranked_pairs(scores: np.ndarray, limit: int) -> np.ndarray:
    """Returns (K, 2) (point, leg index) of the at most `limit` best-scoring pairs of `scores` (N_o, L), best first
    (ties in index order); -inf scores (pairs a wrapper rules out) are left out."""
    order = np.argsort(-scores, axis=None, kind="stable")[:limit]
    order = order[np.isfinite(scores.ravel()[order])]
    return np.stack(np.unravel_index(order, scores.shape), axis=1)


def reachable_mask(reachable, pairs: np.ndarray, motion_map: np.ndarray) -> np.ndarray:
    """Returns (K,) bool: which of `pairs` (K, 2) of (point, leg index) `reachable(leg_index, points (k,), motions
    (k, 3)) -> (k,) bool` accepts, with the motions of `motion_map` (N_o, L, 3). One call per leg."""
    ok = np.zeros(len(pairs), dtype=bool)
    for leg in np.unique(pairs[:, 1]):
        rows = pairs[:, 1] == leg
        ok[rows] = reachable(int(leg), pairs[rows, 0], motion_map[pairs[rows, 0], leg])
    return ok


def first_reachable(reachable, pairs: np.ndarray, motion_map: np.ndarray) -> int | None:
    """Returns the index into `pairs` (K, 2) of (point, leg index) of the first one that
    `reachable(leg_index, points (k,), motions (k, 3)) -> (k,) bool` accepts, or None. One call per leg."""
    ok = reachable_mask(reachable, pairs, motion_map)
    return int(np.argmax(ok)) if ok.any() else None


class ReachabilityFilter(pcpolicy.PointCloudPolicy):
    """The wrapped policy's highest-scoring (point, leg) pair that the env's controller can reach.

    policy: a pcpolicy.Policy or FlowPolicy (or a wrapper with `scored_maps`; -inf scores are never chosen);
    env: the LegManipEnv it acts in, or anything with its `reachable_actions(leg, point_indices, motions)`
    (queried for reachability at the current robot state); max_candidates: how many top pairs to test before
    giving up and returning the top pair anyway (the controller then reports it unreachable); chunk: pairs tested
    per call.
    """

    def __init__(self, policy, env, *, max_candidates: int = 64, chunk: int = 8):
        if max_candidates < 1 or chunk < 1:
            raise ValueError(f"max_candidates and chunk must be >= 1, got {max_candidates}, {chunk}")
        self.policy = policy
        self.env = env
        self.legs = policy.legs
        self.max_candidates = int(max_candidates)
        self.chunk = int(chunk)
        self.tested = 0  # pairs tested so far
        self.skipped = 0  # acts whose top pair was unreachable and a lower-ranked one was chosen
        self.exhausted = 0  # acts where none of the top max_candidates was reachable

    def act(self, observation: pcpolicy.Observation) -> pcpolicy.Action:
        """The best-scoring reachable (point, leg) and its motion; the top pair if none of the tested is."""
        obs = as_observation(observation)
        scores, motions = scored_maps(self.policy, obs)
        if np.any(np.isnan(scores)) or np.any(np.isposinf(scores)):
            raise ValueError("the policy's score map contains NaN or +inf values")
        if np.all(np.isneginf(scores)):
            raise ValueError("the policy's score map rules out every (point, leg) pair (all -inf)")
        pairs = ranked_pairs(scores, self.max_candidates)
        for start in range(0, len(pairs), self.chunk):
            chunk = pairs[start:start + self.chunk]
            k = first_reachable(self._reachable, chunk, motions)
            self.tested += len(chunk)
            if k is not None:
                self.skipped += int(start + k > 0)
                return self._action(*chunk[k], motions)
        self.exhausted += 1
        return self._action(*pairs[0], motions)

    def _reachable(self, leg_index: int, points: np.ndarray, motions: np.ndarray) -> np.ndarray:
        return self.env.reachable_actions(self.legs[leg_index], points, motions)

    def stats(self) -> dict:
        """Returns the counters: pairs tested, acts that skipped their top pair, acts with none reachable."""
        return {"tested": self.tested, "skipped_top": self.skipped, "none_reachable": self.exhausted}

    def _action(self, point: int, leg: int, motions: np.ndarray) -> pcpolicy.Action:
        return pcpolicy.Action(leg=self.legs[int(leg)], point_index=int(point), motion=motions[point, leg])

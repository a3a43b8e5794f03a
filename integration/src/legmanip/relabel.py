"""Hindsight goals for training (HER's "future" strategy, Andrychowicz et al. 2017) on legmanip's tasks.

The goal enters an observation only as the goal flow of its object points, so an ended episode can be replayed
under another goal: the pose the object reached at the same or a later step. The new flows, reward and end are
recomputed from the simulator's poses that each step's info carries (`EnvConfig(relabel_info=True)`); the points
and the action stay those of the real transition. pcpolicy's HybridTD3 stores what `FutureGoalRelabeller`
returns beside the real transitions (`HybridTD3.goal_relabeller`).
"""

from __future__ import annotations

import numpy as np

import pcpolicy
from legmanip.env import step_reward
from legmanip.flow import mean_flow, relative_goal_base
from legmanip.perception import observation_flow


def relabel_step(transition: pcpolicy.EpisodeTransition, step: int, goal_pose: np.ndarray, *,
                 last: bool, min_goal_flow_m: float | None = None) -> pcpolicy.RelabelledTransition | None:
    """Returns the transition `transition` (step `step` of its episode) under the goal `goal_pose`, or None when
    that goal is nearer than `min_goal_flow_m` (mean flow, m) at its observation. The default, the task's success
    threshold, leaves out goals already reached there (the env would have ended the episode before it).

    Args:
      transition: a real transition whose info holds "relabel" (LegManipEnv with relabel_info=True).
      step: its index in the episode.
      goal_pose: (4, 4) the new goal, T_world_object (m).
      last: whether it is the episode's last transition (a goal not reached there is cut off by the time limit).
      min_goal_flow_m: goals nearer than this at the observation are left out (default: the success threshold).
    """
    record = relabel_record(transition)
    threshold = record["success_mean_flow_m"]
    nearest = threshold if min_goal_flow_m is None else max(min_goal_flow_m, threshold)
    if mean_flow(record["model_points"], record["object_pose_before"], goal_pose) < nearest:
        return None
    flow = observation_flow(transition.observation["object_points"],
                            relative_goal_base(record["base_pose_before"], record["object_pose_before"], goal_pose))
    next_flow = observation_flow(transition.next_observation["object_points"],
                                 relative_goal_base(record["base_pose"], record["object_pose"], goal_pose))
    reached = mean_flow(record["model_points"], record["object_pose"], goal_pose)
    success = reached < threshold
    terminated = bool(success or record["ends_episode"])
    reward = step_reward(reached, record["penalty"], success, record["step_cost"])
    return pcpolicy.RelabelledTransition(step=step, goal_flow=flow, next_goal_flow=next_flow,
                                         reward=reward, terminated=terminated,
                                         truncated=bool(last and not terminated))


def relabel_record(transition: pcpolicy.EpisodeTransition) -> dict:
    """Returns the transition's info["relabel"]; ValueError when the env did not record it."""
    record = transition.info.get("relabel")
    if record is None:
        raise ValueError("hindsight relabelling needs the poses in each step's info: build the env with "
                         "EnvConfig(relabel_info=True)")
    return record


class FutureGoalRelabeller:
    """pcpolicy GoalRelabeller: each transition again under up to `k` poses the object reached at that step or a
    later one of its episode, drawn without replacement; those nearer than `min_goal_flow_m` (mean flow at the
    transition's observation, m; default: the success threshold) are left out, e.g. to keep goals as far as the
    task's."""

    def __init__(self, k: int = 2, seed: int = 0, min_goal_flow_m: float | None = None):
        if k < 1:
            raise ValueError(f"k must be >= 1 relabelled goals per transition, got {k}")
        if min_goal_flow_m is not None and not (np.isfinite(min_goal_flow_m) and min_goal_flow_m >= 0.0):
            raise ValueError(f"min_goal_flow_m must be a finite distance >= 0 (m), got {min_goal_flow_m}")
        self.k = k
        self.min_goal_flow_m = min_goal_flow_m
        self._rng = np.random.default_rng(seed)

    def __call__(self, episode: list[pcpolicy.EpisodeTransition]) -> list[pcpolicy.RelabelledTransition]:
        """Returns the episode's transitions under hindsight goals (those nearer than the minimum left out)."""
        reached = [relabel_record(transition)["object_pose"] for transition in episode]
        relabelled = []
        for step, transition in enumerate(episode):
            later = np.arange(step, len(episode))
            for j in np.sort(self._rng.choice(later, size=min(self.k, len(later)), replace=False)):
                item = relabel_step(transition, step, reached[j], last=step == len(episode) - 1,
                                    min_goal_flow_m=self.min_goal_flow_m)
                if item is not None:
                    relabelled.append(item)
        return relabelled

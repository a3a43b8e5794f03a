"""`legmanip train`: HybridTD3 on a task, resumable, with TensorBoard logs, periodic evaluation and checkpoints.

Everything that training has saved survives a killed process: the model, its optimisers, the replay buffer
and the counters are written atomically every `--checkpoint-every` env steps to OUT/checkpoint, and
`--resume` continues from there with the same step count. Each checkpoint's policy is also kept as
OUT/policies/policy_<steps>.pt, to choose among after the run.
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import json
import os
import shutil
import sys
import time
from pathlib import Path

import numpy as np
import torch
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

import pcpolicy
from legmanip.env import START_PHASES, EnvConfig, LegManipEnv, parse_executor_overrides
from legmanip.evaluate import bundled_checkpoint, make_policy, run_episodes, summarise, with_reach_filter
from legmanip.executor import ExecutorConfig, make_executor
from legmanip.map_constraints import add_constraint_arguments, constraint_record, plugged_in_constraint
from legmanip.methods import RANKED_METHODS, TRAINABLE_METHODS, constraint_error, method_legs, tip_shield_error
from legmanip.reach_filter import ReachabilityFilter, first_reachable, ranked_pairs
from legmanip.reach_map import DEFAULT_RESOLUTION_M, ReachGrid, ReachMapConstraint, reach_constraint
from legmanip.relabel import FutureGoalRelabeller
from legmanip.tasks import parse_task_overrides
from legmanip.tip_shield import TipShieldConstraint
from pcpolicy import spaces as pc_spaces
from pcpolicy.maps import location_probabilities


def method_overrides(method: str, motion_scale_m: float) -> dict:
    """Returns the HybridTD3 settings that make a method: the paper's baselines learn only part of the action."""
    if method == "random-location":
        return {"location_policy": "random"}
    if method == "flow":
        return {"motion_policy": "flow", "flow_motion_scale": motion_scale_m}
    return {}


#: Behaviour priors `legmanip train --prior` can act with.
PRIORS = ("planning", "low-push", "flow")
#: The low-push prior's contact height above the object's lowest point (m): the foot, a 2.3 cm sphere, meets an
#: upright face no lower than its radius, and a box standing on its side at friction 1.0 slides while the contact is
#: below about half its base (2-5 cm). Session 16's probe: after the planner's flip, 8 of 20 box-flip-push episodes
#: succeed with these pushes against 2 of 20 with the standing-box push policy.
LOW_PUSH_HEIGHT_M = 0.03
#: The low-push prior's flip lift (PlanningPolicy.flip_lift): dragged up as well as sideways, a wide flat box tips
#: instead of sliding. Session 16's probe: one flip step brings the goal face up in 35 of 40 box-flip-push episodes,
#: against 28 of 40 in up to two steps for the paper's horizontal flip; with the low pushes, 13 of 20 succeed.
LOW_PUSH_FLIP_LIFT = 0.55


def make_prior(name: str, task: str, legs: tuple[str, ...], checkpoint: Path | None, seed: int,
               motion_scale_m: float):
    """Returns the behaviour prior `name` acting over `legs`; a flow prior with other legs, or none to load, raises."""
    if name == "planning":
        return pcpolicy.PlanningPolicy(legs=legs, motion_scale=motion_scale_m)
    if name == "low-push":  # the planner, pushing horizontally low on the trailing side and flipping with a lift
        return pcpolicy.PlanningPolicy(legs=legs, motion_scale=motion_scale_m, contact_height=LOW_PUSH_HEIGHT_M,
                                       push_down=0.0, flip_lift=LOW_PUSH_FLIP_LIFT)
    if name != "flow":
        raise ValueError(f"unknown prior {name!r}; expected one of {PRIORS}")
    try:
        prior = make_policy("flow", task, checkpoint, seed, motion_scale_m)
    except FileNotFoundError as error:
        raise SystemExit(f"--prior flow: {error}") from error
    if not set(prior.legs) <= set(legs):  # its actions must be actions of the policy being trained
        raise SystemExit(f"--prior flow: the flow policy acts with legs {list(prior.legs)}, the trained policy with "
                         f"{list(legs)}")
    return prior


def make_env_factory(config: EnvConfig, seed: int, rank: int):
    """Returns a thunk that builds one monitored environment (for vectorised training)."""

    def build():
        torch.set_num_threads(1)
        env = Monitor(LegManipEnv(config), info_keywords=("is_success",))
        env.reset(seed=seed * 1000 + rank)
        return env

    return build


def make_vec_env(config: EnvConfig, n_envs: int, seed: int):
    """Returns `n_envs` environments, in subprocesses when more than one (one per core)."""
    factories = [make_env_factory(config, seed, rank) for rank in range(n_envs)]
    if n_envs == 1:
        return DummyVecEnv(factories)
    return SubprocVecEnv(factories, start_method="forkserver")


def save_atomically(model: pcpolicy.HybridTD3, directory: Path) -> None:
    """Writes the full training state to `directory` so that a kill mid-write leaves the old one intact."""
    staging = directory.with_name(directory.name + ".tmp")
    if staging.exists():
        shutil.rmtree(staging)
    model.save_training_state(staging)
    if directory.exists():
        old = directory.with_name(directory.name + ".old")
        if old.exists():
            shutil.rmtree(old)
        directory.rename(old)
        staging.rename(directory)
        shutil.rmtree(old)
    else:
        staging.rename(directory)


class RolloutReachFilter:
    """HybridTD3 action filter: a rollout's sampled (point, leg) that the leg cannot reach is replaced by a
    reachable one, so that training steps are not spent on contacts the controller refuses (evaluation and the
    demo act through `ReachabilityFilter` the same way).

    The replacement is drawn from the same softmax(Q / β) location distribution, restricted to reachable pairs:
    `draws` samples without replacement are tested in one call, the first reachable wins; failing that, the best
    reachable pair of the top `max_candidates`; failing that, the original action stays (and earns its penalty).
    The new pair's motion is the actor map's there plus the rollout's motion noise.

    With `report_refusals` each replaced action is reported in `last_refused` (pcpolicy.RefusedAction) with the
    reward the env would give it (LegManipEnv.unreachable_step_reward), for HybridTD3.store_refused_actions:
    otherwise the critic never sees a refused pair.
    """

    def __init__(self, venv, legs: tuple[str, ...], beta: float, motion_noise: float, seed: int, *,
                 draws: int = 8, max_candidates: int = 32, report_refusals: bool = False):
        self.venv = venv
        self.legs = legs
        self.beta = beta
        self.motion_noise = motion_noise
        self.rng = np.random.default_rng(seed)
        self.draws = draws
        self.max_candidates = max_candidates
        self.report_refusals = report_refusals
        self.replaced = self.kept_unreachable = 0
        self.last_refused: list[pcpolicy.RefusedAction] = []

    def _reachable(self, env_index: int, leg: int, points: np.ndarray, motions: np.ndarray) -> np.ndarray:
        return np.asarray(self.venv.env_method("reachable_actions", self.legs[leg], points, motions,
                                               indices=[env_index])[0])

    def __call__(self, vectors: np.ndarray, choice) -> np.ndarray:
        vectors = vectors.copy()
        self.last_refused = []
        n_legs = choice.q_map.shape[2]
        for i, vector in enumerate(vectors):
            point, leg = int(vector[pc_spaces.POINT_INDEX_SLOT]), int(vector[pc_spaces.LEG_INDEX_SLOT])
            motion_map = choice.motion_map[i]
            if self._reachable(i, leg, np.array([point]), vector[None, pc_spaces.MOTION_SLOTS])[0]:
                continue
            # the rollout's own location distribution, softmax(Q / beta) over points x legs, minus the refused pair
            weights = location_probabilities(torch.as_tensor(choice.q_map[i][None]), self.beta)[0].double().numpy()
            weights[point * n_legs + leg] = 0.0
            n_draws = min(self.draws, int(np.count_nonzero(weights)))
            drawn = (self.rng.choice(choice.q_map[i].size, size=n_draws, replace=False, p=weights / weights.sum())
                     if n_draws else np.empty(0, dtype=np.int64))
            found = None
            # the draws, then the best pairs as evaluation ranks them (a map constraint's -inf: never)
            best = ranked_pairs(choice.q_map[i], self.max_candidates)
            for pairs in (np.stack(np.divmod(drawn, n_legs), axis=1), best):
                k = first_reachable(functools.partial(self._reachable, i), pairs, motion_map)
                if k is not None:
                    found = pairs[k]
                    break
            if found is None:
                self.kept_unreachable += 1
                continue
            if self.report_refusals:
                reward = float(self.venv.env_method("unreachable_step_reward", indices=[i])[0])
                if not np.isfinite(reward):
                    raise ValueError(f"env {i} gave a non-finite reward {reward} for an unreachable step")
                self.last_refused.append(pcpolicy.RefusedAction(env_index=i, action=vector.copy(), reward=reward))
            motion = motion_map[found[0], found[1]]
            if self.motion_noise > 0:
                motion = np.clip(motion + self.rng.normal(0.0, self.motion_noise, size=3), -1.0, 1.0)
            vectors[i, pc_spaces.POINT_INDEX_SLOT] = found[0]
            vectors[i, pc_spaces.LEG_INDEX_SLOT] = found[1]
            vectors[i, pc_spaces.MOTION_SLOTS] = motion
            self.replaced += 1
        return vectors


class TrainingCallback(BaseCallback):
    """Checkpoints and evaluates every so many env steps; logs success to TensorBoard.

    The periodic evaluation acts as `legmanip eval` does by default: a method that ranks contact locations acts on
    its best pair the leg can reach (ReachabilityFilter), so that the training curve tracks the figure eval reports.
    """

    def __init__(self, out: Path, checkpoint_every: int, eval_every: int, eval_env_config: EnvConfig,
                 eval_episodes: int, seed: int, method: str = "ours", tip_shield: dict | None = None,
                 map_constraint: dict | None = None):
        super().__init__()
        # recorded with each evaluation (None without): the shield's settings, the plugged-in constraint's record
        self.tip_shield, self.map_constraint = tip_shield, map_constraint
        self.out = out
        self.method = method
        self.checkpoint_every = checkpoint_every
        self.eval_every = eval_every
        self.eval_env_config = eval_env_config
        self.eval_episodes = eval_episodes
        self.seed = seed
        self._last_checkpoint = 0
        self._last_eval = 0

    def _on_training_start(self) -> None:
        self._last_checkpoint = self._last_eval = self.num_timesteps

    def _on_step(self) -> bool:
        for info in self.locals.get("infos", []):
            if "episode" in info:
                self.logger.record_mean("rollout/success_rate", float(info.get("is_success", False)))
        reach_filter = getattr(self.model, "action_filter", None)
        if isinstance(reach_filter, RolloutReachFilter):
            self.logger.record("rollout/reach_replaced", reach_filter.replaced)
            self.logger.record("rollout/reach_kept_unreachable", reach_filter.kept_unreachable)
        mask = getattr(self.model, "map_constraint", None)
        if isinstance(mask, ReachMapConstraint) and mask.calls:
            self.logger.record("train/reach_mask_fallback_share", mask.fallbacks / mask.calls)
        if getattr(self.model, "behaviour_prior", None) is not None:
            self.logger.record("rollout/prior_actions", self.model.prior_actions)
        if getattr(self.model, "goal_relabeller", None) is not None:
            self.logger.record("rollout/relabelled_transitions", self.model.relabelled_transitions)
        if getattr(self.model, "store_refused_actions", False):
            self.logger.record("rollout/refused_transitions", self.model.refused_transitions)
        if self.checkpoint_every and self.num_timesteps - self._last_checkpoint >= self.checkpoint_every:
            self._last_checkpoint = self.num_timesteps
            save_atomically(self.model, self.out / "checkpoint")
            # Later policies can be worse (session 8: 87.5 % at 4000 steps, 65 % at 7600, proxy): keep each one
            # (about 0.3 MB) so that the best can be picked after the run.
            kept = self.out / "policies" / f"policy_{self.num_timesteps:07d}.pt"
            kept.parent.mkdir(exist_ok=True)
            shutil.copyfile(self.out / "checkpoint" / "policy.pt", kept)  # the checkpoint already exported it
        if self.eval_every and self.num_timesteps - self._last_eval >= self.eval_every:
            self._last_eval = self.num_timesteps
            self.evaluate()
        return True

    def evaluate(self) -> dict:
        """Runs the current policy greedily on held-out episodes and appends the result to evals.jsonl."""
        env = LegManipEnv(self.eval_env_config)
        policy = with_reach_filter(self.model.to_policy(), self.method, env, enabled=True)
        outcomes = run_episodes(env, policy, self.eval_episodes, seed=10_000 + self.seed)
        env.close()
        result = summarise(outcomes, steps=int(self.num_timesteps), reach_filter=isinstance(policy, ReachabilityFilter),
                           tip_shield=self.tip_shield, map_constraint=self.map_constraint)
        self.logger.record("eval/success_rate", result["success_rate"])
        self.logger.record("eval/mean_final_flow_m", result["mean_final_flow_m"])
        with open(self.out / "evals.jsonl", "a") as log:
            log.write(json.dumps(result) + "\n")
        return result


def _check_resume_matches(train_config_path: Path, settings: dict) -> None:
    """Raises SystemExit naming every setting of `settings` that differs from the run's first command, as
    recorded in its train_config.json: a resumed run continues the same environment. A setting the record does
    not hold (runs from before it was recorded) is not checked."""
    if not train_config_path.exists():
        return
    recorded = json.loads(train_config_path.read_text())
    current = json.loads(json.dumps(settings))  # tuples as lists, as they were recorded
    differing = []
    for name, value in current.items():
        if name not in recorded:
            continue
        if name == "executor" and isinstance(value, dict):
            differing += [f"executor.{key}: {recorded[name].get(key)!r} -> {item!r}"
                          for key, item in value.items() if key in recorded[name] and recorded[name][key] != item]
        elif recorded[name] != value:
            differing.append(f"{name}: {recorded[name]!r} -> {value!r}")
    if differing:
        raise SystemExit(f"--resume would continue {train_config_path.parent} in another environment than the one "
                         f"it was trained in ({'; '.join(differing)}); pass the run's own settings, or train into a "
                         "new --out")


def main(argv: list[str] | None = None) -> int:
    """Trains (or resumes training of) a policy and writes OUT/policy.pt."""
    parser = argparse.ArgumentParser(prog="legmanip train", description=__doc__)
    parser.add_argument("--task", required=True)
    parser.add_argument("--method", default="ours", choices=TRAINABLE_METHODS)
    parser.add_argument("--fidelity", default="proxy", choices=("proxy", "full"))
    parser.add_argument("--sim", default="mujoco", choices=("mujoco", "pybullet"))
    parser.add_argument("--lateral-offset", type=float, nargs=2, default=None, metavar=("LO", "HI"),
                        help="extra lateral object offset range (m), for the leg-selection ablation")
    parser.add_argument("--steps", type=int, required=True, help="total env steps (primitives)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--resume", action="store_true")
    parser.add_argument("--n-envs", type=int, default=2)
    parser.add_argument("--network", default="cpu", choices=("cpu", "paper"))
    parser.add_argument("--proxy-dt", type=float, default=0.002,
                        help="proxy fidelity's simulator/controller period, s (halves the cost at 0.002; the "
                             "proxy-to-full gap is measured, not assumed)")
    parser.add_argument("--learning-starts", type=int, default=None, help="default: min(10000, steps / 5)")
    parser.add_argument("--buffer-size", type=int, default=None,
                        help="replay capacity in transitions (default: --steps, every transition of the run); a "
                             "resumed run keeps its first run's capacity")
    parser.add_argument("--checkpoint-every", type=int, default=200)
    parser.add_argument("--eval-every", type=int, default=0)
    parser.add_argument("--eval-episodes", type=int, default=10)
    parser.add_argument("--no-progress", action="store_true")
    parser.add_argument("--reach-filter", action="store_true",
                        help="replace rollout actions the leg cannot reach by reachable draws from the same "
                             "location distribution (RolloutReachFilter)")
    parser.add_argument("--init-from", type=Path, default=None, metavar="POLICY_PT",
                        help="start a fresh run from a trained policy's actor and critic (fine-tuning on another "
                             "task); the replay buffer, optimisers and counters start empty")
    parser.add_argument("--prior", default=None, choices=PRIORS,
                        help="behaviour prior: a fraction --prior-fraction of rollout steps, warm-up included, act "
                             "with 'planning' (the scripted planner over this method's legs), 'low-push' (the "
                             "planner pushing horizontally 3 cm above the object's lowest point and flipping with an "
                             "upward lift) or 'flow' (a trained "
                             "flow baseline: learned location, goal-flow motion; --prior-checkpoint) plus the "
                             "motion noise, so that the replay buffer holds its pushes; TD3 learns off-policy")
    parser.add_argument("--prior-fraction", type=float, default=0.25)
    parser.add_argument("--prior-bc-weight", type=float, default=0.0, metavar="W",
                        help="weight of a behaviour-cloning term in the actor loss toward the prior's motions, on "
                             "the prior's transitions (pcpolicy HybridTD3.prior_bc_weight); 0 (default): plain TD3")
    parser.add_argument("--prior-margin-weight", type=float, default=0.0, metavar="W",
                        help="weight of DQfD's large-margin term in the critic loss, so that the critic ranks the "
                             "prior's contact locations first on its transitions (pcpolicy "
                             "HybridTD3.prior_margin_weight); 0 (default): plain TD3")
    parser.add_argument("--prior-margin", type=float, default=0.1, metavar="Q",
                        help="the margin (in Q units) of --prior-margin-weight")
    parser.add_argument("--prior-checkpoint", type=Path, default=None, metavar="POLICY_PT",
                        help="the flow baseline that --prior flow acts with (default: the task's bundled one)")
    parser.add_argument("--executor", action="append", default=None, metavar="NAME=VALUE",
                        help="override an ExecutorConfig setting after the task's own (repeatable), e.g. "
                             "approach_clearance_m=0.035 to train a push policy with the raised approach")
    parser.add_argument("--task-set", action="append", default=None, metavar="NAME=VALUE",
                        help="override a task setting (repeatable; ranges as LO,HI), e.g. object_friction=1.0 or "
                             "box_height=0.05,0.10; recorded in train_config.json and checked on --resume")
    parser.add_argument("--start-checkpoint", default="", metavar="POLICY_PT",
                        help="the trained flip policy of --start-phase policy-flip")
    parser.add_argument("--start-phase", default="", choices=START_PHASES,
                        help="start-state curriculum for the push after a flip (flip tasks): 'planning-flip' begins "
                             "each episode once the planning baseline's flip has brought the goal face up, "
                             "'policy-flip' once the trained flip policy --start-checkpoint's has "
                             "(EnvConfig.start_phase); the periodic evaluations start the same way")
    parser.add_argument("--tip-shield", action="store_true",
                        help="train under the tip shield (legmanip.tip_shield.TipShieldConstraint as "
                             "HybridTD3.map_constraint): once the goal face is up, the rollout, the TD target and "
                             "the actor loss see only low, level pushes; evaluate the result with `legmanip eval "
                             "--tip-shield`. Recorded in train_config.json and checked on --resume")
    parser.add_argument("--learning-rate", type=float, default=None, metavar="LR",
                        help="Adam step size of actor and critic for a fresh run (default: pcpolicy's, 1e-4, the "
                             "paper's); recorded in train_config.json; a resumed run keeps the rate it saved")
    parser.add_argument("--relabel-goals", type=int, default=0, metavar="K",
                        help="hindsight relabelling (HER, 'future'): each ended episode's transitions are stored "
                             "again under up to K poses the object reached at the same or a later step "
                             "(legmanip.relabel); 0 (default): none. The default --buffer-size grows to hold them")
    parser.add_argument("--relabel-min-flow", type=float, default=None, metavar="M",
                        help="--relabel-goals leaves out goals whose mean flow at the step's observation is under M "
                             "(m; default: the task's success threshold, i.e. goals already reached)")
    parser.add_argument("--step-cost", type=float, default=0.0, metavar="C",
                        help="subtracted from the reward of every step that does not reach the goal "
                             "(EnvConfig.step_cost; 0, the default, is the paper's reward); recorded in "
                             "train_config.json and checked on --resume")
    parser.add_argument("--store-refusals", action="store_true",
                        help="with --reach-filter: each rollout action the filter replaces is also stored as the "
                             "step it would have been, unreachable: back to the same observation, with the env's "
                             "reward for it (pcpolicy HybridTD3.store_refused_actions), so that the critic learns "
                             "which pairs the leg cannot reach. Recorded in train_config.json")
    parser.add_argument("--reach-mask", type=float, nargs="?", const=DEFAULT_RESOLUTION_M, default=None,
                        metavar="CELL_M",
                        help="weigh only pairs the leg can reach in the rollout's softmax, the TD target and the "
                             "actor loss (legmanip.reach_map.ReachMapConstraint as HybridTD3.map_constraint, inside "
                             "the tip shield's when both are on): the legs' reach tabulated at the stand of a reset "
                             f"episode in cells of CELL_M (default {DEFAULT_RESOLUTION_M} m), built at the first "
                             "start (about 45 s a crouch level at 1 cm) and kept in RUN/reach_grid.npz. Recorded in "
                             "train_config.json and checked on --resume")
    parser.add_argument("--learner-threads", type=int, default=None,
                        help="torch threads for the gradient updates (default: every core; SB3 alternates "
                             "collecting and updating, so the env workers, one thread each, are idle then)")
    add_constraint_arguments(parser, "train under this map constraint (HybridTD3.map_constraint: the rollout, the TD "
                                     "target and the actor loss rank only the pairs it allows, with its motions); "
                                     "evaluate the policy with the same --map-constraint")
    args = parser.parse_args(argv)
    user_constraint, constraint_settings = plugged_in_constraint(parser, args)
    # what train_config.json records of it, and what --resume must match
    constraint_entry = None if user_constraint is None else constraint_record(
        args.map_constraint, constraint_settings, user_constraint, with_stats=False)
    try:
        executor_overrides = parse_executor_overrides(args.executor)
        task_overrides = parse_task_overrides(args.task_set)
    except ValueError as error:
        parser.error(str(error))
    if not 0.0 <= args.prior_fraction <= 1.0:
        parser.error(f"--prior-fraction must be in [0, 1], got {args.prior_fraction}")
    if not (np.isfinite(args.prior_bc_weight) and args.prior_bc_weight >= 0.0):
        parser.error(f"--prior-bc-weight must be a finite number >= 0, got {args.prior_bc_weight}")
    if args.prior_bc_weight > 0.0 and args.prior is None:
        parser.error("--prior-bc-weight clones the prior's motions; it needs --prior")
    for flag, value in (("--prior-margin-weight", args.prior_margin_weight), ("--prior-margin", args.prior_margin)):
        if not (np.isfinite(value) and value >= 0.0):
            parser.error(f"{flag} must be a finite number >= 0, got {value}")
    if args.prior_margin_weight > 0.0 and args.prior is None:
        parser.error("--prior-margin-weight ranks the prior's locations first; it needs --prior")
    if args.prior_checkpoint is not None and args.prior != "flow":
        parser.error("--prior-checkpoint names the policy of --prior flow; it needs --prior flow")
    if args.tip_shield and tip_shield_error(args.method):
        parser.error(tip_shield_error(args.method))
    if args.reach_mask is not None and not (np.isfinite(args.reach_mask) and args.reach_mask > 0.0):
        parser.error(f"--reach-mask must be a positive cell size (m), got {args.reach_mask}")
    if args.reach_mask is not None and constraint_error("--reach-mask", args.method):
        parser.error(constraint_error("--reach-mask", args.method))
    if args.store_refusals and not args.reach_filter:
        parser.error("--store-refusals stores the actions the rollout reach filter replaces; it needs --reach-filter")
    if not (np.isfinite(args.step_cost) and args.step_cost >= 0.0):
        parser.error(f"--step-cost must be a finite number >= 0, got {args.step_cost}")
    if args.relabel_goals < 0:
        parser.error(f"--relabel-goals must be >= 0, got {args.relabel_goals}")
    if args.relabel_min_flow is not None and not (np.isfinite(args.relabel_min_flow) and args.relabel_min_flow >= 0):
        parser.error(f"--relabel-min-flow must be a finite distance >= 0 (m), got {args.relabel_min_flow}")
    if args.relabel_min_flow is not None and args.relabel_goals == 0:
        parser.error("--relabel-min-flow filters the goals of --relabel-goals; it needs --relabel-goals K > 0")
    if args.learning_rate is not None and not (np.isfinite(args.learning_rate) and 0.0 < args.learning_rate < 1.0):
        parser.error(f"--learning-rate must be a number in (0, 1), got {args.learning_rate}")
    shield = TipShieldConstraint() if args.tip_shield else None
    # 2 threads instead of 1 cut a critic update from 133 to 85 ms on this machine (pcpolicy bench).
    torch.set_num_threads(max(1, args.learner_threads or os.cpu_count() or 1))

    # Environments
    legs = method_legs(args.method)
    overrides = dict(task_overrides) | ({"lateral_offset_m": tuple(args.lateral_offset)} if args.lateral_offset else {})
    env_config = EnvConfig(task=args.task, sim=args.sim, fidelity=args.fidelity, legs=legs,
                           executor=ExecutorConfig(proxy_dt=args.proxy_dt), task_overrides=tuple(overrides.items()),
                           executor_overrides=executor_overrides, start_phase=args.start_phase,
                           start_checkpoint=str(args.start_checkpoint), relabel_info=args.relabel_goals > 0,
                           step_cost=args.step_cost)
    motion_scale_m = env_config.executor_config().motion_scale_m
    checkpoint = args.out / "checkpoint"
    if args.resume and (checkpoint / "model.zip").exists():  # refused before any environment starts
        _check_resume_matches(args.out / "train_config.json", {
            "task": args.task, "method": args.method, "fidelity": args.fidelity, "sim": args.sim,
            "proxy_dt": args.proxy_dt, "lateral_offset_m": args.lateral_offset,
            "task_overrides": dict(task_overrides) or None,
            "start_phase": args.start_phase or None,
            "start_checkpoint": _sha256(Path(args.start_checkpoint)) if args.start_checkpoint else None,
            "executor": dataclasses.asdict(env_config.executor_config()),
            "tip_shield": None if shield is None else shield.settings(), "step_cost": args.step_cost,
            "reach_mask_m": args.reach_mask, "map_constraint": constraint_entry})
    prior, prior_checkpoint = None, None
    if args.prior is not None:  # refused before any environment starts
        if args.method not in ("ours", "ours-left-leg"):  # the baselines would stop being themselves
            raise SystemExit(f"--prior trains 'ours' or 'ours-left-leg' only, not {args.method}")
        if args.prior == "flow":  # resolved once: the policy loaded is the one recorded
            prior_checkpoint = args.prior_checkpoint or bundled_checkpoint(args.task, "flow")
        prior = make_prior(args.prior, args.task, legs, prior_checkpoint, args.seed,
                           motion_scale_m)
    env = make_vec_env(env_config, args.n_envs, args.seed)
    args.out.mkdir(parents=True, exist_ok=True)

    # Model: fresh or resumed
    if args.resume and (checkpoint / "model.zip").exists():
        model = pcpolicy.HybridTD3.load_training_state(checkpoint, env)
        model.set_logger(_logger(args.out))
        print(f"resumed from {checkpoint} at {model.num_timesteps} env steps", file=sys.stderr)
        if args.init_from is not None:
            print("note: --init-from applies to a fresh run only; the resumed networks are kept", file=sys.stderr)
        if args.learning_rate is not None and args.learning_rate != model.config.learning_rate:
            print(f"note: --learning-rate applies to a fresh run only; the resumed run keeps "
                  f"{model.config.learning_rate}", file=sys.stderr)
        with open(args.out / "resumes.jsonl", "a") as log:  # what each continuation ran with
            log.write(json.dumps({"at_steps": int(model.num_timesteps), "command": "legmanip train " + " ".join(
                argv if argv is not None else sys.argv[1:]), "legmanip": _versions()}) + "\n")
        capacity = model.replay_buffer.buffer_size * model.replay_buffer.n_envs  # SB3 stores per env
        if args.steps > capacity:
            print(f"note: the replay buffer holds {capacity} transitions; beyond that the oldest are replaced",
                  file=sys.stderr)
    else:
        if args.resume:
            print(f"no checkpoint in {checkpoint}: starting fresh", file=sys.stderr)
        learning_starts = args.learning_starts if args.learning_starts is not None else min(10_000, args.steps // 5)
        # The replay buffer holds every transition of the run (800 points x 3 per observation, twice), and up to
        # --relabel-goals relabelled ones of each: size it to the run rather than to SB3's 1M default, which would
        # not fit in memory.
        rate = {} if args.learning_rate is None else {"learning_rate": args.learning_rate}
        capacity = args.buffer_size or args.steps * (1 + args.relabel_goals)
        agent_config = pcpolicy.default_config(legs=legs, scale=args.network, learning_starts=learning_starts,
                                               buffer_size=max(capacity, 1),
                                               **method_overrides(args.method, motion_scale_m), **rate)
        model = pcpolicy.HybridTD3("PointCloudPolicy", env, agent_config, seed=args.seed)
        if args.init_from is not None:
            model.init_from_policy(pcpolicy.Policy.from_checkpoint(args.init_from))
        model.set_logger(_logger(args.out))
        (args.out / "train_config.json").write_text(json.dumps({
            "command": "legmanip train " + " ".join(argv if argv is not None else sys.argv[1:]),
            "task": args.task, "method": args.method, "fidelity": args.fidelity, "sim": args.sim,
            "seed": args.seed, "steps": args.steps, "n_envs": args.n_envs, "network": args.network,
            "proxy_dt": args.proxy_dt, "lateral_offset_m": args.lateral_offset,
            "task_overrides": dict(task_overrides) or None,
            "executor_overrides": dict(executor_overrides) or None,
            "start_phase": args.start_phase or None,
            "start_checkpoint": _sha256(Path(args.start_checkpoint)) if args.start_checkpoint else None,
            "executor": dataclasses.asdict(env_config.executor_config()),
            "learning_starts": learning_starts, "learning_rate": agent_config.learning_rate,
            "legmanip": _versions(),
            "prior": args.prior, "prior_fraction": args.prior_fraction if args.prior else None,
            "prior_bc_weight": args.prior_bc_weight if args.prior else None,
            "prior_margin_weight": args.prior_margin_weight if args.prior else None,
            "prior_margin": args.prior_margin if args.prior else None,
            "prior_checkpoint": None if prior_checkpoint is None else {
                "path": str(prior_checkpoint), "sha256": _sha256(Path(prior_checkpoint))},
            "tip_shield": None if shield is None else shield.settings(),
            "relabel_goals": args.relabel_goals, "relabel_min_flow_m": args.relabel_min_flow,
            "step_cost": args.step_cost, "store_refusals": args.store_refusals, "reach_mask_m": args.reach_mask,
            "map_constraint": constraint_entry,
            "init_from": None if args.init_from is None else {
                "path": str(args.init_from), "sha256": _sha256(args.init_from)},
        }, indent=2))

    # Learn
    if args.reach_filter:
        if args.method not in RANKED_METHODS:
            raise SystemExit(f"--reach-filter needs a method that ranks locations ({', '.join(RANKED_METHODS)}); "
                             f"{args.method} would stop being itself")
        model.action_filter = RolloutReachFilter(env, legs, model.beta, model.config.exploration_noise,
                                                 seed=args.seed + int(model.num_timesteps),
                                                 report_refusals=args.store_refusals)
        model.store_refused_actions = args.store_refusals
    # the map constraints, innermost first: the plugged-in one, the tip shield, the reach mask
    model.map_constraint = pcpolicy.chain_map_constraints(user_constraint, shield)
    if args.reach_mask is not None:
        grid = _reach_grid(args.out / "reach_grid.npz", env_config, legs, args.seed, args.reach_mask)
        executor = make_executor(args.fidelity, env_config.executor_config())
        model.map_constraint = reach_constraint(grid, executor, inner=model.map_constraint, legs=legs)
    if args.relabel_goals > 0:
        model.goal_relabeller = FutureGoalRelabeller(args.relabel_goals, seed=args.seed + int(model.num_timesteps),
                                                     min_goal_flow_m=args.relabel_min_flow)
    if prior is not None:
        model.behaviour_prior = prior
        model.prior_fraction = args.prior_fraction
        model.prior_bc_weight = args.prior_bc_weight
        model.prior_margin_weight, model.prior_margin = args.prior_margin_weight, args.prior_margin
    remaining = args.steps - int(model.num_timesteps)
    callback = TrainingCallback(args.out, args.checkpoint_every, args.eval_every, env_config, args.eval_episodes,
                                args.seed, args.method, tip_shield=None if shield is None else shield.settings(),
                                map_constraint=constraint_entry)
    started = time.perf_counter()
    if remaining > 0:
        model.learn(remaining, callback=callback, reset_num_timesteps=False, progress_bar=not args.no_progress)
    save_atomically(model, checkpoint)
    policy_path = model.to_policy().save(args.out / "policy.pt")
    env.close()
    print(json.dumps({"policy": str(policy_path), "env_steps": int(model.num_timesteps),
                      "wall_s": round(time.perf_counter() - started, 1)}))
    return 0


def _reach_grid(path: Path, env_config: EnvConfig, legs: tuple[str, ...], seed: int, cell_m: float) -> ReachGrid:
    """Returns the run's ReachGrid: read from `path` when an earlier start built it, else built in cells of `cell_m`
    (m) at the stand of the env's episode `seed` after reset and written there (so that a resumed run masks as
    before)."""
    if path.exists():
        grid = ReachGrid.load(path)
        if grid.legs != tuple(legs) or grid.resolution_m != cell_m:
            raise SystemExit(f"{path} tabulates legs {grid.legs} in {grid.resolution_m} m cells; this run asks for "
                             f"{tuple(legs)} in {cell_m} m cells")
        return grid
    env = LegManipEnv(env_config)
    env.reset(seed=seed)
    executor = env.executor
    started = time.perf_counter()
    grid = ReachGrid.build(executor.model, executor.controller_config, env.robot_state(), legs, resolution_m=cell_m)
    env.close()
    print(f"reach grid {grid.reached.shape} built in {time.perf_counter() - started:.0f} s", file=sys.stderr)
    grid.save(path)
    return grid


def _logger(out: Path):
    from stable_baselines3.common.logger import configure

    # SB3's CSV writer truncates progress.csv: keep the rows of earlier (interrupted) runs beside it.
    progress = out / "tb" / "progress.csv"
    if progress.exists() and progress.stat().st_size > 0:
        part = 1
        while (progress.parent / f"progress.{part}.csv").exists():
            part += 1
        progress.rename(progress.parent / f"progress.{part}.csv")
    return configure(str(out / "tb"), ["tensorboard", "csv"])


def _sha256(path: Path) -> str:
    import hashlib

    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def _versions() -> dict:
    import legctl
    import legmanip
    import legsim
    import ptreg

    return {"legmanip": legmanip.__version__, "legsim": legsim.__version__, "legctl": legctl.__version__,
            "ptreg": ptreg.__version__, "pcpolicy": pcpolicy.__version__, "numpy": np.__version__,
            "torch": torch.__version__}

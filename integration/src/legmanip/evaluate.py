"""`legmanip eval`: success rate of a policy or baseline on a task, with a 95 % interval.

Episode i of seed S is the same drawn episode for every method (tasks.episodes), so methods are compared
on identical objects, goals and start poses.
"""

from __future__ import annotations

import argparse
import dataclasses
import hashlib
import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import legctl
import legmanip
import legsim
import pcpolicy
import ptreg
from legmanip.env import START_PHASES, EnvConfig, LegManipEnv, check_executor_settings, parse_executor_overrides
from legmanip.map_constraints import (
    ConstrainedPolicy,
    add_constraint_arguments,
    constraint_record,
    plugged_in_constraint,
)
from legmanip.methods import (
    METHODS,
    RANKED_METHODS,
    SHIELDED_METHODS,
    constraint_error,
    method_legs,
    tip_shield_error,
)
from legmanip.reach_filter import ReachabilityFilter
from legmanip.reach_map import ReachGrid, ReachMapConstraint, ReachMasked, reach_constraint
from legmanip.report import wilson_interval
from legmanip.tasks import episodes, parse_task_overrides
from legmanip.tip_shield import TipShield
from legmanip.walk_plan import WALK_HEADINGS

CHECKPOINT_DIR = Path(__file__).parent / "checkpoints"
RERANKED_METHODS = ("ours",)  # what legmanip.rerank's candidates are drawn from: the critic map


def bundled_ranker(checkpoint: Path | str | None) -> Path | None:
    """Returns the shipped candidate ranker (legmanip.rerank) fitted to a bundled policy file's candidates, or
    None where none ships."""
    if checkpoint is None:
        return None
    path = CHECKPOINT_DIR / "rankers" / Path(checkpoint).name
    return path if Path(checkpoint).parent == CHECKPOINT_DIR and path.exists() else None


def default_ranker(task: str, method: str, bundled: Path | None) -> Path | None:
    """Returns the shipped ranker a bundled policy acts with by default on `task` (its card's `default_for` lists the
    task: measured to help on several seeds in both simulators), or None: for another method, a policy not bundled
    (`bundled` None: the run gave its own checkpoint), a task the card leaves out, or a card whose proposer is not
    this very policy file (a ranker is fitted to one policy's candidates)."""
    ranker = bundled_ranker(bundled) if method in RERANKED_METHODS else None
    card = None if ranker is None else ranker.with_suffix(".json")
    if card is None or not card.is_file():
        return None
    record = json.loads(card.read_text())
    if task not in record.get("default_for", ()) or record.get("proposer_sha256") != _sha256(bundled):
        return None
    return ranker


def ranker_acting_settings(ranker: Path | str) -> dict:
    """Returns the RankedChoice settings (gate_cm, caution, n_pairs) a ranker file's card (its .json, as a bundled
    ranker ships with) says it acts with, defaults where it has no card or the card leaves one out."""
    card = Path(ranker).with_suffix(".json")
    acts_with = (json.loads(card.read_text()).get("acts_with") or {}) if card.is_file() else {}
    return {"gate_cm": float(acts_with.get("gate_cm", 0.0)), "caution": float(acts_with.get("caution", 1.0)),
            "n_pairs": int(acts_with.get("pairs", 6))}


def bundled_checkpoint(task: str, method: str, variant: str | None = None) -> Path | None:
    """Returns the shipped checkpoint of a learned method on a task, or None where none ships.

    Looks for `{task}__{method}__{variant}.pt` when a variant is asked for (e.g. "lateral": trained with the
    leg-selection ablation's lateral object offsets), then `{task}__{method}.pt`, then that name in `aliases.json`
    (a policy trained on one task that also serves another, e.g. box-push-fixed's goals lie inside
    box-push-random's), then `any__{method}.pt`.
    """
    name = f"{task}__{method}"
    aliases_path = CHECKPOINT_DIR / "aliases.json"
    aliases = json.loads(aliases_path.read_text()) if aliases_path.exists() else {}
    variant_name = f"{name}__{variant}" if variant else None
    for stem in (variant_name, name, aliases.get(name), f"any__{method}"):
        if stem is not None and (CHECKPOINT_DIR / f"{stem}.pt").exists():
            return CHECKPOINT_DIR / f"{stem}.pt"
    return None


def bundled_checkpoint_of_run(task: str, method: str, checkpoint: str | Path | None,
                              variant: str | None = None) -> Path | None:
    """Returns the bundled checkpoint a run of `method` on `task` acts with, whose record's `acts_with` then applies:
    None for the planning baseline, for a run given its own `checkpoint`, and where none ships."""
    if checkpoint is not None or method == "planning":
        return None
    return bundled_checkpoint(task, method, variant)


def bundled_acts_with(checkpoint: Path | None) -> tuple[str, dict]:
    """Returns (the record's file name, its `acts_with`) of a bundled policy file: what it was measured with;
    ("", {}) for no file or a policy without a record."""
    record_path = None if checkpoint is None else Path(checkpoint).with_suffix(".json")
    if record_path is None or not record_path.exists():
        return "", {}
    return record_path.name, json.loads(record_path.read_text()).get("acts_with") or {}


def bundled_acting_settings(checkpoint: Path | None) -> tuple[tuple[tuple[str, object], ...], bool]:
    """Returns the executor settings ((name, value), ...) and whether the tip shield is on that a bundled policy
    acts with (its record's `acts_with`: what it was measured with), or ((), False) for a policy without them."""
    name, acts_with = bundled_acts_with(checkpoint)
    executor = tuple(sorted((acts_with.get("executor") or {}).items()))
    check_executor_settings(executor, f"{name}'s acts_with")
    return executor, bool(acts_with.get("tip_shield", False))


#: The bundled-checkpoint variant that `legmanip eval --lateral-offset` asks for first.
LATERAL_VARIANT = "lateral"

# The default acting path at full fidelity walks closer (the paper's Walking state) where the chosen contact fails
# the reach test, and that test also asks for the push this far (m) past the contact: session 40 measured the pair
# (multi-push-random 282 -> 304 of 400 episodes; 0.02 and 0.03 m were no better than 0.01).
WALKING_PUSH_REACH_M = 0.01


def acting_mode(fidelity: str, walk_closer: bool | None,
                executor_overrides: tuple[tuple[str, object], ...]) -> tuple[bool, tuple[tuple[str, object], ...]]:
    """Returns (walk_closer, executor_overrides) of a run: `walk_closer` None means the default, which walks at
    full fidelity and never at proxy fidelity (the held trunk cannot walk); a run that walks gets
    `push_reach_m=WALKING_PUSH_REACH_M` unless its overrides set push_reach_m. ValueError for walking at proxy
    fidelity or an unknown fidelity."""
    if fidelity not in ("full", "proxy"):
        raise ValueError(f"unknown fidelity {fidelity!r}; expected 'full' or 'proxy'")
    if walk_closer and fidelity != "full":
        raise ValueError("walking closer needs --fidelity full (the proxy holds the trunk: nothing walks)")
    walks = fidelity == "full" if walk_closer is None else bool(walk_closer)
    overrides = dict(executor_overrides)
    if walks and "push_reach_m" not in overrides:
        overrides["push_reach_m"] = WALKING_PUSH_REACH_M
    return walks, tuple(overrides.items())


def bundled_recentre_m(checkpoint: Path | None) -> float | None:
    """Returns the re-centring distance (m; should_walk) a bundled policy acts with where the run walks (its record's
    `acts_with.recentre_m`), or None for a policy without one. ValueError, naming the record, for a value that is
    not a positive distance."""
    name, acts_with = bundled_acts_with(checkpoint)
    value = acts_with.get("recentre_m")
    if value is None:
        return None
    if not (isinstance(value, (int, float)) and np.isfinite(value) and value > 0.0):
        raise ValueError(f"{name}'s acts_with.recentre_m must be a positive distance (m), got {value!r}")
    return float(value)


def recentring(walks: bool, recentre_m: float | None, default_m: float | None = None) -> float | None:
    """Returns the re-centring distance (m) a run walks by (should_walk), or None where it re-centres nothing:
    `recentre_m` None means the default, `default_m` (a bundled policy's bundled_recentre_m) where the run walks;
    0 turns it off (walk only where the contact is out of reach). ValueError for a negative or non-finite
    distance, or a positive one on a run that does not walk."""
    if recentre_m is None:
        return default_m if walks else None
    if not (np.isfinite(recentre_m) and recentre_m >= 0.0):
        raise ValueError(f"the re-centring distance must be a finite distance >= 0 (m), got {recentre_m}")
    if recentre_m > 0.0 and not walks:
        raise ValueError("re-centring walks closer; this run does not walk (--no-walk-closer or proxy fidelity)")
    return float(recentre_m) if recentre_m > 0.0 else None


def add_walking_arguments(parser: argparse.ArgumentParser) -> None:
    """Adds the walking flags `legmanip eval` and `legmanip demo` share: --walk-closer, --walk-heading, --recentre-m
    (resolved by walking_settings)."""
    parser.add_argument("--walk-closer", action=argparse.BooleanOptionalAction, default=None,
                        help="where the chosen contact is out of the leg's reach, walk closer first (the paper's "
                             "Walking state; not a step) and choose again, at most once a step. Default: on at full "
                             "fidelity, where the reach test then also asks for the push 1 cm past the contact "
                             "(--executor push_reach_m=0.01, unless set), so that the robot walks to a contact whose "
                             "push the workspace would stop short of the object; off at proxy fidelity. "
                             "--no-walk-closer holds the robot's place (every result before legmanip 0.1.41 that "
                             "does not say it walked). Recorded in the JSON; the report keeps the modes apart")
    parser.add_argument("--walk-heading", default=None, choices=WALK_HEADINGS,
                        help="how a walk closer heads: 'goal' (default), along the object's way to its goal, going "
                             "round the object first where the turn is large, so that the goal lies ahead of the "
                             "object as at the start; 'keep', the robot's heading (every walk before legmanip "
                             "0.1.42). Recorded in the JSON (walk_heading) where the run walks")
    parser.add_argument("--recentre-m", type=float, default=None, metavar="M",
                        help="walking closer: also walk before a push where the object lies more than M (m) from its "
                             "nominal place ahead of a pushing foot, so that each push starts from the episode's "
                             "start geometry (at most once a step). Default where the run walks: the bundled "
                             "policy's record's acts_with.recentre_m (box-flip-push's policy: 0.10, since legmanip "
                             "0.1.43), else none; 0 walks only where the contact is out of reach. Recorded in the "
                             "JSON (recentre_m)")


def walking_settings(parser: argparse.ArgumentParser, args: argparse.Namespace,
                     executor_overrides: tuple[tuple[str, object], ...], bundled: Path | None,
                     ) -> tuple[bool, tuple[tuple[str, object], ...], str, float | None]:
    """Returns (walk_closer, executor_overrides, walk_heading, recentre_m) of a run from add_walking_arguments'
    flags (acting_mode, recentring with the bundled policy's bundled_recentre_m); parser.error for walking flags
    on a run that cannot walk (proxy fidelity) or does not (--no-walk-closer)."""
    try:
        walk_closer, executor_overrides = acting_mode(args.fidelity, args.walk_closer, executor_overrides)
        recentre_m = recentring(walk_closer, args.recentre_m, bundled_recentre_m(bundled))
    except ValueError as error:
        parser.error(str(error))
    if args.walk_heading is not None and not walk_closer:
        parser.error("--walk-heading sets how a walk closer heads; this run does not walk (--no-walk-closer or "
                     "proxy fidelity)")
    return walk_closer, executor_overrides, args.walk_heading or EnvConfig.walk_heading, recentre_m


def make_policy(method: str, task: str, checkpoint: str | Path | None, seed: int, motion_scale_m: float):
    """Returns an object with `act(Observation) -> Action` for a method; unknown methods and missing
    checkpoints raise."""
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r}; expected one of {METHODS}")
    if checkpoint is not None and not Path(checkpoint).exists():
        raise FileNotFoundError(f"checkpoint {checkpoint} does not exist")
    if method == "planning":
        return pcpolicy.PlanningPolicy(legs=method_legs(method), motion_scale=motion_scale_m)
    # The baselines learn part of the action (trained by `legmanip train --method <baseline>`): random-location
    # acts with the learned motion at a uniform point, flow with the learned location and the goal flow.
    path = Path(checkpoint) if checkpoint else bundled_checkpoint(task, method)
    if path is None:
        raise FileNotFoundError(
            f"no checkpoint for method {method!r} on task {task!r}: pass --checkpoint or train one with "
            f"`legmanip train --task {task} --method {method}`")
    policy = pcpolicy.Policy.from_checkpoint(path)
    if method == "random-location":
        return pcpolicy.RandomLocationPolicy(policy, seed=seed)
    if method == "flow":
        return pcpolicy.FlowPolicy(policy, motion_scale=motion_scale_m)
    return policy


def with_reach_filter(policy, method: str, env: LegManipEnv, enabled: bool):
    """Returns the policy behind the reachability filter where `enabled` and the method ranks locations."""
    return ReachabilityFilter(policy, env) if enabled and method in RANKED_METHODS else policy


@dataclass(frozen=True)
class ActingStack:
    """What acts in an env, outermost first: the policy that acts (behind the reachability filter where it is on),
    the tip shield it acts under (None without), the map that policy ranks by (a critic-map policy's
    `critic_map`, shielded or masked where the shield or the reach mask is on; None for a method without one), and
    the reach mask it acts under (None without)."""

    policy: object
    shield: TipShield | None
    scorer: object | None
    reach_mask: ReachMapConstraint | None = None


def acting_stack(policy, method: str, env: LegManipEnv, *, tip_shield: bool, reach_filter: bool,
                 reach_grid: ReachGrid | None = None, map_constraint=None) -> ActingStack:
    """Returns `policy` (from make_policy) as eval and the demo act with it: under `map_constraint` (a plugged-in
    pcpolicy map constraint, legmanip.map_constraints) where one is given, under the tip shield where `tip_shield`,
    under the reach mask of `reach_grid` where one is given (for a policy trained with `legmanip train
    --reach-mask`), each applied in that order, then behind the reachability filter where `reach_filter` and the
    method ranks locations."""
    for name, given in (("a reach mask", reach_grid is not None), ("a map constraint", map_constraint is not None)):
        if given and (constraint_error(name, method) or not isinstance(policy, pcpolicy.Policy)):
            raise ValueError(constraint_error(name, method) or f"{name} constrains a critic-map pcpolicy.Policy, "
                             f"not {type(policy).__name__}")
    shield = TipShield(policy) if tip_shield else None
    # the constraints the policy ranks under, innermost first; the shield's copy keeps its own counters
    inner = pcpolicy.chain_map_constraints(map_constraint, shield.constraint if shield else None)
    mask = None if reach_grid is None else reach_constraint(reach_grid, env.executor, inner=inner, legs=policy.legs)
    constraint = mask or inner
    if shield:
        shield.policy.map_constraint = constraint
        acting = shield
    elif mask is not None:
        acting = ReachMasked(policy, mask)
    elif constraint is not None:
        acting = ConstrainedPolicy(policy, constraint)
    else:
        acting = policy
    scorer = acting.policy if acting is not policy else policy if hasattr(policy, "critic_map") else None
    return ActingStack(with_reach_filter(acting, method, env, enabled=reach_filter), shield, scorer, mask)


@dataclass(frozen=True, kw_only=True)
class EpisodeOutcome:
    """One evaluated episode."""

    index: int
    object_name: str  # the mesh's name, or "box" with its size
    success: bool
    final_flow_m: float
    steps: int
    falls: int
    unreachable: int
    wall_s: float
    start_phase_ok: bool | None = None  # with a start phase: whether its flip brought the goal face up
    walks: int = 0  # walks closer (run_episodes' walk_closer), not steps


def object_label(obj) -> str:
    """Returns how an eval JSON names an episode's object (tasks.ObjectChoice): the mesh's name (with its height
    scale where it is not 1), or "box" with its size in cm."""
    if obj.kind == "mesh":
        return obj.name if obj.height_scale == 1.0 else f"{obj.name} (height x{obj.height_scale:.2f})"
    return "box " + " x ".join(f"{100 * extent:.1f}" for extent in obj.size) + " cm"


def reset_seed(seed: int, index: int) -> int:
    """Returns the env.reset seed of episode `index` of an evaluation with `seed` (camera noise and any other
    randomness of the reset), so that a diagnostic replays exactly the episodes `legmanip eval` ran."""
    return seed * 100_003 + index


def reset_to_episode(env: LegManipEnv, seed: int, index: int, drawn: list | None = None):
    """Resets `env` to episode `index` of an evaluation with `seed`, exactly as `legmanip eval` starts it; returns
    (observation, info, episode). `drawn` is that evaluation's episode list where the caller has drawn it."""
    if index < 0:
        raise ValueError(f"episode index must be >= 0, got {index}")
    if drawn is None:
        drawn = episodes(env.task, index + 1, seed, object_names=env._object_names())
    episode = drawn[index]
    obs, info = env.reset(seed=reset_seed(seed, index), options={"episode": episode})
    return obs, info, episode


def should_walk(env: LegManipEnv, action: pcpolicy.Action, recentre_m: float | None = None) -> bool:
    """Returns whether the robot walks closer (LegManipEnv.walk_closer) before acting `action`: where the contact
    fails the controller's reach test, or, with `recentre_m` (m), where the object lies more than that from its
    nominal place (LegManipEnv.object_off_place_m), so that the push starts from the episode's start geometry.
    eval's and the demo's loops share it; each walks at most once a step."""
    if recentre_m is not None and env.object_off_place_m() > recentre_m:
        return True
    return not reachable_now(env, action)


def choose_or_walk(env: LegManipEnv, policy, observation: pcpolicy.Observation, may_walk: bool,
                   recentre_m: float | None = None) -> tuple[pcpolicy.Action | None, dict | None]:
    """Returns (the policy's action, None), or (None, LegManipEnv.walk_closer's record) where the robot walked
    instead (should_walk): `may_walk` says whether it may walk now (eval's and the demo's loops: walking closer,
    and no walk yet this step). Re-centring is tested before the policy chooses, which it then need not do."""
    if may_walk and recentre_m is not None and env.object_off_place_m() > recentre_m:
        return None, env.walk_closer()
    action = policy.act(observation)
    if may_walk and should_walk(env, action):
        return None, env.walk_closer()
    return action, None


def run_episodes(env: LegManipEnv, policy, n: int, seed: int, progress: bool = False,
                 walk_closer: bool = False, recentre_m: float | None = None) -> list[EpisodeOutcome]:
    """Returns the outcomes of `n` episodes of `env` under `policy` (episode i drawn from (seed, i)).
    `walk_closer`: where the contact the policy chose fails the controller's reach test (or, with `recentre_m`,
    the object has left its nominal place by more than that; should_walk), the robot first walks closer
    (LegManipEnv.walk_closer; not a step) and the policy chooses again, at most once a step."""
    if recentre_m is not None and not (walk_closer and np.isfinite(recentre_m) and recentre_m > 0.0):
        raise ValueError(f"recentre_m needs walk_closer and a positive distance (m), got {recentre_m}")
    drawn = episodes(env.task, n, seed, object_names=env._object_names())
    outcomes = []
    for i in range(n):
        started = time.perf_counter()
        obs, info, episode = reset_to_episode(env, seed, i, drawn)
        # A start phase (EnvConfig.start_phase) acts before the policy; its steps and failures count.
        steps = info["steps"]
        falls, unreachable = info.get("start_falls", 0), info.get("start_unreachable", 0)
        walks, walked, ended_walking = 0, False, False
        done = info["is_success"] or info["fell"] or falls > 0
        while not done:
            action, walk = choose_or_walk(env, policy, pcpolicy.Observation.from_dict(obs),
                                          walk_closer and not walked, recentre_m)
            if walk is not None:
                # Walked
                walks, walked = walks + 1, True
                falls += int(walk["fell"])
                if walk["fell"] or walk["lost_sight"]:
                    ended_walking = True
                    break
                obs = env.observation.to_dict()
                continue
            # Act
            walked = False
            vector = pcpolicy.spaces.encode_action(action, env.config.legs)
            obs, _, terminated, truncated, info = env.step(vector)
            steps += 1
            falls += int(info["fell"])
            unreachable += int(info["unreachable"])
            done = terminated or truncated
        name = object_label(episode.obj)
        outcomes.append(EpisodeOutcome(index=i, object_name=name,
                                       success=bool(info["is_success"]) and not ended_walking,
                                       final_flow_m=env.mean_flow(),
                                       steps=steps, falls=falls, unreachable=unreachable,
                                       wall_s=time.perf_counter() - started,
                                       start_phase_ok=info.get("start_phase_ok"), walks=walks))
        if progress:
            print(f"episode {i}: success={outcomes[-1].success} flow={outcomes[-1].final_flow_m:.3f} m "
                  f"steps={steps}" + (f" walks={walks}" if walk_closer else ""), file=sys.stderr)
    return outcomes


def reachable_now(env: LegManipEnv, action: pcpolicy.Action) -> bool:
    """Returns whether the controller's reach test accepts `action` at `env`'s current robot state."""
    return bool(env.reachable_actions(action.leg, np.array([action.point_index]),
                                      np.asarray(action.motion, dtype=np.float64)[None])[0])


def component_versions() -> dict[str, str]:
    """Returns the version of legmanip and of each component it composes (a result belongs to these)."""
    return {module.__name__: module.__version__ for module in (legmanip, legsim, legctl, ptreg, pcpolicy)}


def summarise(outcomes: list[EpisodeOutcome], **header) -> dict:
    """Returns the eval JSON of a list of outcomes."""
    n = len(outcomes)
    successes = sum(o.success for o in outcomes)
    lo, hi = wilson_interval(successes, n)
    return header | {
        "episodes": n,
        "success_rate": successes / n,
        "ci95": [lo, hi],
        "mean_final_flow_m": float(np.mean([o.final_flow_m for o in outcomes])),
        "mean_steps": float(np.mean([o.steps for o in outcomes])),
        "falls": int(sum(o.falls for o in outcomes)),
        "unreachable": int(sum(o.unreachable for o in outcomes)),
        "walks": int(sum(o.walks for o in outcomes)),
        "wall_s": float(sum(o.wall_s for o in outcomes)),
        # with a start phase: in how many episodes its flip brought the goal face up
        "start_phase_ok": (None if all(o.start_phase_ok is None for o in outcomes)
                           else int(sum(bool(o.start_phase_ok) for o in outcomes))),
        "per_episode": [{"index": o.index, "object": o.object_name, "success": o.success,
                         "final_flow_m": round(float(o.final_flow_m), 5), "steps": o.steps,
                         "unreachable": o.unreachable, "falls": o.falls, "walks": o.walks}
                        | ({} if o.start_phase_ok is None else {"start_phase_ok": o.start_phase_ok})
                        for o in outcomes],
    }


def main(argv: list[str] | None = None) -> int:
    """Evaluates a method on a task and prints (or writes) the JSON summary."""
    parser = argparse.ArgumentParser(prog="legmanip eval", description=__doc__)
    parser.add_argument("--task", required=True)
    parser.add_argument("--method", required=True, choices=METHODS)
    parser.add_argument("--sim", default="mujoco", choices=("mujoco", "pybullet"))
    parser.add_argument("--fidelity", default="full", choices=("full", "proxy"))
    parser.add_argument("--episodes", type=int, default=40)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--objects", default=None, help="a directory of .obj meshes (m) replacing the object set")
    parser.add_argument("--split", default="test", choices=("train", "test"), help="multi-object split")
    parser.add_argument("--lateral-offset", type=float, nargs=2, default=None, metavar=("LO", "HI"),
                        help="extra lateral object offset range (m), for the leg-selection ablation")
    parser.add_argument("--checkpoint", default=None)
    parser.add_argument("--pose-source", default="ground_truth",
                        help="'ground_truth', 'registration[:<ptreg method>]' (goal flow from the camera alone, every "
                             "frame on its own, as the paper) or 'tracking[:<ptreg method>]' (from the task's "
                             "relative goal at the start, then registration near the last estimate and the goal)")
    parser.add_argument("--no-reach-filter", action="store_true",
                        help="act on the critic map's top pair even when the leg cannot reach it "
                             "(default for ours/ours-left-leg/flow: the best reachable pair)")
    parser.add_argument("--executor", action="append", default=None, metavar="NAME=VALUE",
                        help="override an ExecutorConfig setting after the task's own (repeatable), e.g. "
                             "approach_clearance_m=0 for the straight approach; recorded in the JSON")
    parser.add_argument("--task-set", action="append", default=None, metavar="NAME=VALUE",
                        help="override a task setting (repeatable; ranges as LO,HI), e.g. object_friction=1.0; "
                             "recorded in the JSON, and the report keeps such rows apart")
    parser.add_argument("--start-checkpoint", default="", metavar="POLICY_PT",
                        help="the trained flip policy of --start-phase policy-flip")
    parser.add_argument("--start-phase", default="", choices=START_PHASES,
                        help="flip tasks: 'planning-flip' lets the planning baseline flip first, 'policy-flip' the "
                             "trained flip policy --start-checkpoint (with the task's executor), then the method "
                             "acts (EnvConfig.start_phase); recorded in the JSON, and the report keeps such rows apart")
    parser.add_argument("--tip-shield", action="store_true",
                        help="ours/ours-left-leg: once the goal face is up, act on low, level pushes only "
                             "(legmanip.tip_shield.TipShield; the setting of a policy trained with `legmanip train "
                             "--tip-shield`; a bundled policy whose record says it acts with the shield gets it "
                             "without the flag); recorded in the JSON, and the report keeps such rows apart")
    parser.add_argument("--reach-mask", type=Path, default=None, metavar="GRID_NPZ",
                        help="ours/ours-left-leg: rank only pairs this reach grid reaches (legmanip.reach_map."
                             "ReachMasked; the setting of a policy trained with `legmanip train --reach-mask`, whose "
                             "run keeps its grid in RUN/reach_grid.npz); recorded in the JSON")
    add_constraint_arguments(parser, "rank only the pairs this map constraint allows, with its motions")
    parser.add_argument("--rerank", default=None, metavar="RANKER_PT|bundled|none",
                        help="choose among the policy's candidates (its pick, more reachable pairs, its pick at half "
                             "motion) with a learned one-step ranker (legmanip rerank); 'bundled': the one shipped "
                             "for the bundled policy; 'none': the policy's own pick. Default: 'bundled' where that "
                             "ranker's card names the task in its default_for (box-flip-push, multi-push-random) and "
                             "the run uses the bundled policy behind its reachability filter, with no reach mask or "
                             "map constraint; 'none' otherwise")
    parser.add_argument("--rerank-gate", type=float, default=None, metavar="CM",
                        help="with --rerank: override the policy's pick only where the ranker predicts this much "
                             "more progress (cm; default 0, or a bundled ranker's card's acts_with)")
    parser.add_argument("--rerank-caution", type=float, default=None, metavar="K",
                        help="with --rerank and an ensemble: a candidate's score is the members' mean minus K "
                             "times their spread (default 1, or a bundled ranker's card's acts_with)")
    parser.add_argument("--rerank-pairs", type=int, default=None, metavar="N",
                        help="with --rerank: how many reachable pairs the candidates hold besides the pick at half "
                             "motion (legmanip.lookahead.lookahead_candidates; default 6, or a bundled ranker's "
                             "card's acts_with)")
    add_walking_arguments(parser)
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--out", type=Path, default=None, help="also write the JSON here")
    parser.add_argument("--progress", action="store_true")
    args = parser.parse_args(argv)
    user_constraint, constraint_settings = plugged_in_constraint(parser, args)
    if args.tip_shield and tip_shield_error(args.method):
        parser.error(tip_shield_error(args.method))
    if args.reach_mask is not None and constraint_error("--reach-mask", args.method):
        parser.error(constraint_error("--reach-mask", args.method))
    if args.reach_mask is not None and not args.reach_mask.is_file():
        parser.error(f"--reach-mask: no grid file {args.reach_mask}")
    if args.rerank == "none":
        args.rerank = None
    elif args.rerank is None:
        args.rerank = "default"  # resolved once the bundled policy is known
    if args.rerank not in (None, "default") and (args.method not in RERANKED_METHODS or args.no_reach_filter):
        parser.error(f"--rerank chooses among the reachable candidates of a critic-map policy "
                     f"({', '.join(RERANKED_METHODS)}), behind the reachability filter")
    if any(value is not None and not value >= 0 for value in (args.rerank_gate, args.rerank_caution)):
        parser.error(f"--rerank-gate and --rerank-caution must be >= 0, got {args.rerank_gate}, {args.rerank_caution}")
    if args.rerank_pairs is not None and args.rerank_pairs < 1:
        parser.error(f"--rerank-pairs must be >= 1, got {args.rerank_pairs}")

    try:
        task_overrides = parse_task_overrides(args.task_set)
    except ValueError as error:
        parser.error(str(error))
    overrides = dict(task_overrides) | {"object_split": args.split}
    if args.objects:
        overrides["objects_dir"] = args.objects
    if args.lateral_offset:
        overrides["lateral_offset_m"] = tuple(args.lateral_offset)
    try:
        executor_overrides = parse_executor_overrides(args.executor)
    except ValueError as error:
        parser.error(str(error))
    # With a lateral offset, the policy trained with lateral offsets (where one ships) acts.
    bundled = bundled_checkpoint_of_run(args.task, args.method, args.checkpoint,
                                        LATERAL_VARIANT if args.lateral_offset else None)
    # A bundled policy acts with the executor settings and shield it was measured with; the command line wins.
    acting_executor, acting_shield = bundled_acting_settings(bundled)
    # And with its ranker where the ranker's card makes it the default for this task, on the plain acting path.
    rerank_by_default = False
    if args.rerank == "default":
        plain_path = not (args.no_reach_filter or args.reach_mask or user_constraint is not None)
        args.rerank = "bundled" if plain_path and default_ranker(args.task, args.method, bundled) else None
        rerank_by_default = args.rerank is not None
    if args.rerank is None and any(value is not None for value in (args.rerank_gate, args.rerank_caution,
                                                                    args.rerank_pairs)):
        parser.error("--rerank-gate, --rerank-caution and --rerank-pairs act only with a ranker (--rerank; none "
                     "acts by default on this run)")
    executor_overrides = tuple((dict(acting_executor) | dict(executor_overrides)).items())
    walk_closer, executor_overrides, walk_heading, recentre_m = walking_settings(parser, args, executor_overrides,
                                                                                 bundled)
    tip_shield = args.tip_shield or (acting_shield and args.method in SHIELDED_METHODS)
    config = EnvConfig(task=args.task, sim=args.sim, fidelity=args.fidelity, legs=method_legs(args.method),
                       task_overrides=tuple(overrides.items()), executor_overrides=executor_overrides,
                       pose_source=args.pose_source, start_phase=args.start_phase,
                       start_checkpoint=args.start_checkpoint,
                       walk_heading=walk_heading)
    env = LegManipEnv(config)
    policy = make_policy(args.method, args.task, args.checkpoint or bundled, args.seed,
                         env.executor_config.motion_scale_m)
    grid = ReachGrid.load(args.reach_mask) if args.reach_mask else None
    stack = acting_stack(policy, args.method, env, tip_shield=tip_shield,
                         reach_filter=not args.no_reach_filter and args.rerank is None,
                         reach_grid=grid, map_constraint=user_constraint)
    policy, shield, mask = stack.policy, stack.shield, stack.reach_mask
    ranker_path = None
    if args.rerank is not None:
        from legmanip.rerank import RankedChoice, load_rankers

        ranker_path = bundled_ranker(args.checkpoint or bundled) if args.rerank == "bundled" else Path(args.rerank)
        if ranker_path is None or not ranker_path.is_file():
            parser.error(f"--rerank: no ranker file {args.rerank}" if args.rerank != "bundled" else
                         f"--rerank bundled: no ranker ships for {args.checkpoint or bundled}")
        # A bundled ranker acts with its card's settings (as a bundled policy with its record's acts_with).
        settings = ranker_acting_settings(ranker_path) if args.rerank == "bundled" else {}
        settings |= {name: value for name, value in (("gate_cm", args.rerank_gate), ("caution", args.rerank_caution),
                                                     ("n_pairs", args.rerank_pairs)) if value is not None}
        policy = RankedChoice(policy, env, load_rankers(ranker_path), **settings)
    outcomes = run_episodes(env, policy, args.episodes, args.seed, progress=args.progress,
                            walk_closer=walk_closer, recentre_m=recentre_m)
    env.close()
    filtered = isinstance(policy, ReachabilityFilter)
    result = summarise(outcomes, task=args.task, method=args.method, sim=args.sim, fidelity=args.fidelity,
                       seed=args.seed, split=args.split if "multi" in args.task else None,
                       objects_dir=str(args.objects) if args.objects else None,
                       pose_source=args.pose_source, checkpoint=str(args.checkpoint) if args.checkpoint else None,
                       bundled_checkpoint=bundled.name if bundled else None,
                       # which file acted: a bundled name can ship another policy in a later release
                       checkpoint_sha256=_sha256(args.checkpoint or bundled) if (args.checkpoint or bundled) else None,
                       lateral_offset_m=list(args.lateral_offset) if args.lateral_offset else None,
                       task_overrides=dict(task_overrides) or None, start_phase=args.start_phase or None,
                       start_checkpoint=args.start_checkpoint or None,
                       reach_filter=filtered or ranker_path is not None, walk_closer=walk_closer,
                       walk_heading=config.walk_heading if walk_closer else None,
                       recentre_m=recentre_m,
                       reach_filter_stats=policy.stats() if filtered else None,
                       rerank=None if ranker_path is None else {
                           "ranker_file": str(ranker_path), "ranker_sha256": _sha256(ranker_path),
                           "by_default": rerank_by_default, **policy.stats()},
                       executor_overrides=dict(executor_overrides) or None,
                       executor=dataclasses.asdict(env.executor_config), versions=component_versions(),
                       tip_shield=None if shield is None else shield.constraint.settings() | shield.stats(),
                       reach_mask=None if mask is None else {
                           "grid_file": str(args.reach_mask), "grid_sha256": _sha256(args.reach_mask),
                           **mask.settings(), "observations": mask.calls, "fallbacks": mask.fallbacks},
                       map_constraint=None if user_constraint is None else constraint_record(
                           args.map_constraint, constraint_settings, user_constraint))
    emit_json(result, compact=args.json, out=args.out)
    return 0


def _sha256(path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def emit_json(result: dict, *, compact: bool, out: Path | None) -> None:
    """Prints a result as JSON (one line when `compact`) and, when `out` is given, writes it there too."""
    text = json.dumps(result, indent=None if compact else 2)
    print(text)
    if out:
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(text + "\n")

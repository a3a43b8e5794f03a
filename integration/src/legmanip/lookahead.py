"""A privileged ceiling: a policy's candidates tried in exact copies of the simulator, the best one kept.

At every step the policy proposes candidates: its own pick (the reachability filter's: the best-ranked reachable
(point, leg) pair), the next best-ranked reachable pairs whose contacts lie at least `min_gap_m` from those already
kept, and its pick with half the motion. Each runs on `LegManipEnv.snapshot()` (simulator, controller, executor),
and the episode goes on from the copy that leaves the object nearest its goal (one that wins, first; with a flip
penalty, an outcome whose goal still tilts the object's up axis by more than FLIP_TILT_DEG counts that much farther,
so that a flip beats a slide toward the goal: greedy least flow loses flip episodes). It reads the
true simulator, so it is not a method a robot could run: it measures how far choosing among what the policy already
proposes, perfectly for one step, would take it. MuJoCo only (a PyBullet simulator cannot be copied).

    legmanip lookahead --task multi-push-random --episodes 40 --seed 1 --json
    legmanip lookahead --task box-flip-push --flip-penalty 0.10 --episodes 40 --seed 1 --json
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import (
    EpisodeOutcome,
    acting_stack,
    bundled_acting_settings,
    bundled_checkpoint_of_run,
    component_versions,
    emit_json,
    make_policy,
    object_label,
    reset_to_episode,
    summarise,
)
from legmanip.reach_filter import ranked_pairs, reachable_mask, scored_maps
from legmanip.tasks import episodes as episodes_of

#: The goal tilt (deg) above which an outcome counts as not yet flipped (the tip shield's and the planner's test).
FLIP_TILT_DEG = 45.0
JITTER_SCALE_SD = 0.03  # a jittered run's push length: N(1, this) times the candidate's
JITTER_TURN_SD_DEG = 2.0  # and its direction turned by N(0, this) degrees


def lookahead_candidates(env: LegManipEnv, ranker, *, n_pairs: int = 6, min_gap_m: float = 0.015,
                         ranked: int = 256, filter_ranks: int = 64) -> list[pcpolicy.Action]:
    """Returns the candidates of `ranker` (anything `scored_maps` reads) at `env`'s last observation: the filter's
    pick (the first reachable pair of the top `filter_ranks`), then reachable pairs of the top `ranked` whose
    contacts (base frame) lie at least `min_gap_m` (m) from every kept one, up to `n_pairs` pairs, then the pick
    with half its motion. Where none of the top `filter_ranks` is reachable: the top pair alone (the filter's
    fallback, which the controller refuses)."""
    if n_pairs < 1 or not min_gap_m >= 0 or ranked < filter_ranks or filter_ranks < 1:
        raise ValueError(f"need n_pairs >= 1, min_gap_m >= 0 and ranked >= filter_ranks >= 1, got {n_pairs}, "
                         f"{min_gap_m}, {ranked}, {filter_ranks}")
    obs = env.observation
    scores, motions = scored_maps(ranker, obs)
    legs = ranker.legs
    pairs = ranked_pairs(scores, ranked)
    if not len(pairs):
        raise ValueError("the policy's score map rules out every (point, leg) pair (all -inf)")
    reachable = reachable_mask(lambda leg, points, pushes: env.reachable_actions(legs[leg], points, pushes),
                               pairs, motions)

    def action(point, leg, scale=1.0):
        return pcpolicy.Action(leg=legs[int(leg)], point_index=int(point), motion=scale * motions[point, leg])

    first = np.flatnonzero(reachable[:filter_ranks])
    if not len(first):
        return [action(*pairs[0])]
    kept = [tuple(pairs[first[0]])]
    for index in np.flatnonzero(reachable):
        if len(kept) == n_pairs:
            break
        point, leg = pairs[index]
        if index != first[0] and all(np.linalg.norm(obs.object_points[point] - obs.object_points[p]) >= min_gap_m
                                     for p, _ in kept):
            kept.append((point, leg))
    return [action(*pair) for pair in kept] + [action(*kept[0], scale=0.5)]


@dataclasses.dataclass(frozen=True)
class LookaheadStep:
    """One step of run_lookahead_episodes: every candidate tried in a copy of the env, and the one kept."""

    episode: int
    step: int
    object_name: str  # as eval JSON names it
    observation: pcpolicy.Observation  # before the step
    flow_before_m: float  # mean goal flow before the step (m)
    candidates: list  # pcpolicy.Action, lookahead_candidates' order
    flows_m: list  # mean flow each candidate left (m)
    chosen: int  # the index of the candidate the episode went on from
    next_options: list | None  # how many candidates each outcome leaves (1: none reachable, 0: episode over)
    tilt_before_deg: float = 0.0  # how far the goal tilts the object's up axis before the step (deg)
    tilts_deg: list | None = None  # the same after each candidate (deg)
    jitter_flows_m: list | None = None  # per candidate, the mean flow after each of its jittered runs (m)
    jitter_tilts_deg: list | None = None  # per candidate, the goal tilt after each of its jittered runs (deg)


def goal_tilt_of(env: LegManipEnv) -> float:
    """Returns how far the goal tilts the object's up axis at `env`'s last observation (deg)."""
    obs = env.observation
    return pcpolicy.goal_tilt_deg(obs.object_points, obs.goal_flow)


def jittered(action: pcpolicy.Action, rng: np.random.Generator, *, scale_sd: float = JITTER_SCALE_SD,
             turn_sd_deg: float = JITTER_TURN_SD_DEG) -> pcpolicy.Action:
    """Returns `action` with its push scaled by N(1, `scale_sd`) and turned in xy by N(0, `turn_sd_deg`) degrees,
    clipped to the action space's [-1, 1]: a run of the same candidate as a robot would execute it."""
    if not (scale_sd >= 0 and turn_sd_deg >= 0):
        raise ValueError(f"jitter spreads must be >= 0, got {scale_sd}, {turn_sd_deg}")
    motion = np.asarray(action.motion, dtype=float).copy()
    turn = np.radians(rng.normal(0.0, turn_sd_deg))
    c, s = np.cos(turn), np.sin(turn)
    motion[:2] = [c * motion[0] - s * motion[1], s * motion[0] + c * motion[1]]
    motion = np.clip(motion * rng.normal(1.0, scale_sd), -1.0, 1.0)
    return pcpolicy.Action(leg=action.leg, point_index=action.point_index, motion=motion)


def least_flow(steps_info: list[dict], tilts_deg: list | None = None, flip_penalty_m: float = 0.0) -> int:
    """Returns the index of the first of the step outcomes `steps_info` (env info dicts) that wins, else of the one
    leaving the least mean flow plus `flip_penalty_m` (m) where its goal tilt (`tilts_deg`, deg) is above
    FLIP_TILT_DEG; a fall ranks last."""
    if flip_penalty_m and (tilts_deg is None or len(tilts_deg) != len(steps_info)):
        raise ValueError(f"a flip penalty needs one goal tilt per outcome, got {tilts_deg} for {len(steps_info)}")
    unflipped = [float(t > FLIP_TILT_DEG) for t in tilts_deg] if flip_penalty_m else [0.0] * len(steps_info)
    scores = [-1.0 if info["is_success"] else np.inf if info["fell"] else info["mean_flow_m"] + flip_penalty_m * u
              for info, u in zip(steps_info, unflipped, strict=True)]
    return int(np.argmin(scores))


def _step_copy(env: LegManipEnv, action: pcpolicy.Action) -> tuple[LegManipEnv, dict, bool]:
    """Returns a snapshot of `env` stepped with `action`, its info and whether its episode ended there."""
    twin = env.snapshot()
    *_, terminated, truncated, info = twin.step(pcpolicy.spaces.encode_action(action, env.config.legs))
    return twin, info, terminated or truncated


def run_lookahead_episodes(env: LegManipEnv, ranker, n: int, seed: int, *, n_pairs: int = 6,
                           progress: bool = False, on_step=None, choose=None, next_options: bool = False,
                           on_episode=None, flip_penalty_m: float = 0.0, jitter_runs: int = 0,
                           jitter_seed: int = 0) -> tuple[list[EpisodeOutcome], dict]:
    """Returns the outcomes of `n` episodes (episode i as `legmanip eval --seed seed` draws it) acted by one-step
    lookahead over `ranker`'s candidates (lookahead_candidates), and counters: steps, candidates tried, steps where
    the policy's own pick was kept. `on_step(LookaheadStep)`, where given, hears of every step. `choose(env,
    candidates) -> index`, where given, picks the candidate to go on from instead of the least flow (from the
    observation alone, a deployable chooser: the episodes are then its own, the copies only label them).
    `flip_penalty_m`: the least-flow rule's penalty for an outcome not yet flipped (least_flow). `next_options`:
    also count, for on_step, the candidates each outcome leaves. `on_episode(outcome)` hears of each episode's end.
    `jitter_runs`: also run each candidate this many more times in copies, its push jittered (jittered, drawn from
    `jitter_seed`), for on_step's labels of how repeatable an outcome is; the episode goes on from the runs as
    proposed, so its outcomes do not change."""
    if not (np.isfinite(flip_penalty_m) and flip_penalty_m >= 0):
        raise ValueError(f"flip_penalty_m must be finite and >= 0 (m), got {flip_penalty_m}")
    if jitter_runs < 0:
        raise ValueError(f"jitter_runs must be >= 0, got {jitter_runs}")
    jitter_rng = np.random.default_rng(jitter_seed)
    drawn = episodes_of(env.task, n, seed, object_names=env._object_names())
    outcomes, counts = [], {"steps": 0, "candidates": 0, "own_pick_kept": 0, "jittered_runs": 0}
    for i in range(n):
        started = time.perf_counter()
        _, info, episode = reset_to_episode(env, seed, i, drawn)
        current, steps, falls, unreachable = env, info["steps"], 0, 0
        done = info["is_success"] or info["fell"]
        while not done:
            tried = []
            flow_before = info["mean_flow_m"]
            candidates = lookahead_candidates(current, ranker, n_pairs=n_pairs)
            for candidate in candidates:
                tried.append(_step_copy(current, candidate))
            tilts = [goal_tilt_of(twin) for twin, _, _ in tried] if flip_penalty_m or on_step is not None else None
            jitter_flows, jitter_tilts = ([], []) if jitter_runs else (None, None)
            for candidate in candidates if jitter_runs else ():
                flows_here, tilts_here = [], []
                for _ in range(jitter_runs):
                    twin, twin_info, _ = _step_copy(current, jittered(candidate, jitter_rng))
                    flows_here.append(twin_info["mean_flow_m"])
                    tilts_here.append(goal_tilt_of(twin))
                    twin.close()
                jitter_flows.append(flows_here)
                jitter_tilts.append(tilts_here)
            k = (least_flow([t[1] for t in tried], tilts, flip_penalty_m) if choose is None
                 else int(choose(current, candidates)))
            if not 0 <= k < len(candidates):
                raise ValueError(f"choose returned {k} for {len(candidates)} candidates")
            if on_step is not None:
                options = [0 if over else len(lookahead_candidates(twin, ranker, n_pairs=n_pairs))
                           for twin, _, over in tried] if next_options else None
                on_step(LookaheadStep(i, steps, object_label(episode.obj), current.observation, flow_before,
                                      candidates, [t[1]["mean_flow_m"] for t in tried], k, options,
                                      goal_tilt_of(current), tilts, jitter_flows, jitter_tilts))
            chosen, info, done = tried[k]
            for twin, _, _ in tried:
                if twin is not chosen:
                    twin.close()
            if current is not env:
                current.close()
            current = chosen
            counts["steps"] += 1
            counts["candidates"] += len(tried)
            counts["jittered_runs"] += len(tried) * jitter_runs
            counts["own_pick_kept"] += int(k == 0)
            steps += 1
            falls += int(info["fell"])
            unreachable += int(info["unreachable"])
        if current is not env:
            current.close()
        outcomes.append(EpisodeOutcome(index=i, object_name=object_label(episode.obj), success=bool(info["is_success"]),
                                       final_flow_m=info["mean_flow_m"], steps=steps, falls=falls,
                                       unreachable=unreachable, wall_s=time.perf_counter() - started))
        if on_episode is not None:
            on_episode(outcomes[-1])
        if progress:
            print(f"episode {i}: success={outcomes[-1].success} flow={outcomes[-1].final_flow_m:.3f} m",
                  file=sys.stderr)
    return outcomes, counts


def main(argv: list[str] | None = None) -> int:
    """Runs the lookahead ceiling of a policy on a task and prints (or writes) eval JSON."""
    parser = argparse.ArgumentParser(prog="legmanip lookahead", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--task", required=True)
    parser.add_argument("--fidelity", default="full", choices=("full", "proxy"))
    parser.add_argument("--episodes", type=int, default=40)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--split", default="test", choices=("train", "test"), help="multi-object split")
    parser.add_argument("--checkpoint", default=None, help="the policy that proposes (default: the bundled one)")
    parser.add_argument("--pairs", type=int, default=6, help="(point, leg) pairs tried per step, the pick included")
    parser.add_argument("--flip-penalty", type=float, default=0.0,
                        help="m of flow added to an outcome whose goal still tilts the object by more than 45 deg")
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--out", type=Path, default=None, help="also write the JSON here")
    parser.add_argument("--progress", action="store_true")
    args = parser.parse_args(argv)
    if args.episodes < 1 or args.pairs < 1 or not (np.isfinite(args.flip_penalty) and args.flip_penalty >= 0):
        parser.error(f"--episodes and --pairs must be >= 1 and --flip-penalty >= 0, got {args.episodes}, "
                     f"{args.pairs}, {args.flip_penalty}")
    bundled = bundled_checkpoint_of_run(args.task, "ours", args.checkpoint)
    if args.checkpoint is None and bundled is None:
        parser.error(f"no bundled policy for {args.task}; pass --checkpoint")
    # The bundled policy acts with the executor settings and shield it was measured with.
    executor_overrides, tip_shield = bundled_acting_settings(bundled)
    env = LegManipEnv(EnvConfig(task=args.task, fidelity=args.fidelity, legs=("FL", "FR"),
                                task_overrides=(("object_split", args.split),), executor_overrides=executor_overrides))
    policy = make_policy("ours", args.task, args.checkpoint or bundled, args.seed, env.executor_config.motion_scale_m)
    stack = acting_stack(policy, "ours", env, tip_shield=tip_shield, reach_filter=False)
    outcomes, counts = run_lookahead_episodes(env, stack.policy, args.episodes, args.seed, n_pairs=args.pairs,
                                              progress=args.progress, flip_penalty_m=args.flip_penalty)
    env.close()
    result = summarise(outcomes, task=args.task, method="ours", sim="mujoco", fidelity=args.fidelity,
                       seed=args.seed, split=args.split if "multi" in args.task else None,
                       checkpoint=str(args.checkpoint) if args.checkpoint else None,
                       bundled_checkpoint=bundled.name if bundled else None, reach_filter=True,
                       executor_overrides=dict(executor_overrides) or None,
                       executor=dataclasses.asdict(env.executor_config), versions=component_versions(),
                       tip_shield=None if stack.shield is None else
                       stack.shield.constraint.settings() | stack.shield.stats(),
                       lookahead={"pairs": args.pairs, "privileged": True, "flip_penalty_m": args.flip_penalty,
                                  **counts})
    emit_json(result, compact=args.json, out=args.out)
    return 0

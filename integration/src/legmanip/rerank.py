"""Choosing among a policy's own candidates with a learned one-step ranker (deployable: it reads the observation).

The lookahead ceiling (legmanip.lookahead) shows that the policy already proposes pushes that win most episodes
but does not pick them. This module learns to pick: small MLPs score each candidate (lookahead_candidates: the
policy's pick, more reachable pairs, its pick at half motion) from its geometry in the observation, and the
policy's pick is replaced only where another candidate's cautious score (an ensemble's mean predicted progress
minus its spread) beats it. It is fitted to the lookahead's labels, every candidate run in an exact copy of the
simulator, on training objects and on the states the ranker itself visits (DAgger rounds: `collect` with the last
ranker).

    legmanip rerank collect --task multi-push-random --episodes 80 --seed 104 --out r1.npz [--ranker R.pt]
    legmanip rerank fit --data r0.npz r1.npz --out ranker.pt
    legmanip eval --task multi-push-random --method ours --rerank ranker.pt
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import torch
from torch import nn

import pcpolicy
from legmanip.lookahead import FLIP_TILT_DEG, lookahead_candidates, run_lookahead_episodes

PROGRESS_SCALE_M = 0.05  # the ranker predicts one-step progress in units of this
LIST_TEMPERATURE_M = 0.01  # softness of the listwise target
MAX_SLOTS = 7  # lookahead_candidates' default: 6 pairs and the half motion
FEATURE_SCALE = 10.0  # features in m (and rad / 10) times this: about unit size
N_FEATURES = 26
DATA_KEYS = ("object_points", "goal_flow", "flow_before", "cand_leg", "cand_point", "cand_motion", "cand_flow",
             "cand_valid", "cand_next_options", "episode", "object")
# Goal tilts (deg) before the step and after each candidate: what a flip penalty reads. Files from before legmanip
# 0.1.36 lack them; they load as NaN, which fitting with a flip penalty refuses.
TILT_KEYS = ("tilt_before", "cand_tilt")
# Each candidate's flows (m) and goal tilts (deg) after its jittered runs (collect --jitter-runs K): (S, slots, K).
# What a robust fit averages over; files collected without them lack these keys.
JITTER_KEYS = ("cand_jitter_flow", "cand_jitter_tilt")


def candidate_features(object_points: np.ndarray, goal_flow: np.ndarray, point_index: np.ndarray,
                       motion: np.ndarray, leg_index: np.ndarray, *, motion_scale_m: float) -> np.ndarray:
    """Returns (S, K, N_FEATURES) features of K candidates in each of S states.

    object_points: (S, N, 3) object clouds (m, base frame); goal_flow: (S, N, 3) their goal flows (m);
    point_index: (S, K) contact indices into the cloud; motion: (S, K, 3) pushes in [-1, 1] (times
    `motion_scale_m` in m); leg_index: (S, K) leg indices. Per candidate: contact relative to the centroid, its
    height above the lowest point and as a fraction of the object's height, the push and its length, the goal
    flow at the contact and on average, the cloud's extents, the angle between push and mean flow, the push's
    lever arm about the centroid, the goal's planar motion fitted to the flow (yaw, and the push along its
    translation), whether the push turns the object the goal's way, the mean flow norm, leg and slot.
    """
    s, k = point_index.shape
    if object_points.ndim != 3 or goal_flow.shape != object_points.shape or motion.shape != (s, k, 3) \
            or leg_index.shape != (s, k) or len(object_points) != s:
        raise ValueError(f"expected (S, N, 3) points and flow, (S, K) indices and legs, (S, K, 3) motions; got "
                         f"{object_points.shape}, {goal_flow.shape}, {point_index.shape}, {leg_index.shape}, "
                         f"{motion.shape}")
    if not (np.isfinite(object_points).all() and np.isfinite(goal_flow).all() and np.isfinite(motion).all()):
        raise ValueError("candidate_features: non-finite points, flow or motion")
    rows = np.arange(s)[:, None]
    centroid = object_points.mean(axis=1, keepdims=True)
    low, high = object_points[:, :, 2].min(axis=1)[:, None], object_points[:, :, 2].max(axis=1)[:, None]
    extent = object_points.max(axis=1) - object_points.min(axis=1)
    contact = object_points[rows, point_index]
    flow_at = goal_flow[rows, point_index]
    mean_flow = goal_flow.mean(axis=1, keepdims=True)
    push = motion * motion_scale_m
    push_length = np.linalg.norm(push[..., :2], axis=-1)
    flow_xy = np.broadcast_to(mean_flow[..., :2], push[..., :2].shape)
    cos = (push[..., :2] * flow_xy).sum(-1) / (push_length * np.linalg.norm(flow_xy, axis=-1) + 1e-6)
    direction = push[..., :2] / (push_length[..., None] + 1e-6)
    arm = contact[..., :2] - centroid[..., :2]
    lever = arm[..., 0] * direction[..., 1] - arm[..., 1] * direction[..., 0]  # > 0: turns it anticlockwise
    yaw, shift = planar_motion(object_points, goal_flow)
    along = (direction * shift[:, None]).sum(-1)
    flow_norm = np.linalg.norm(goal_flow, axis=-1).mean(axis=1)

    def each(value):
        return np.broadcast_to(value, (s, k))[..., None]

    parts = [contact - centroid, (contact[..., 2] - low)[..., None], push, np.linalg.norm(push, axis=-1)[..., None],
             flow_at, np.broadcast_to(mean_flow, (s, k, 3)), np.broadcast_to(extent[:, None], (s, k, 3)),
             cos[..., None], leg_index[..., None].astype(float), each(np.arange(k) / (MAX_SLOTS - 1)),
             lever[..., None], each(0.1 * yaw[:, None]), (lever * yaw[:, None])[..., None], along[..., None],
             (0.1 * (contact[..., 2] - low) / (high - low + 1e-6))[..., None], each(flow_norm[:, None])]
    return (np.concatenate(parts, axis=-1) * FEATURE_SCALE).astype(np.float32)


def planar_motion(points: np.ndarray, flow: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Returns (S,) yaw (rad) and (S, 2) translation (m) of the planar rigid motion best fitting (S, N, 3) points
    moved by their (S, N, 3) flow (Procrustes in xy)."""
    a = points[..., :2] - points[..., :2].mean(axis=1, keepdims=True)
    moved = points[..., :2] + flow[..., :2]
    b = moved - moved.mean(axis=1, keepdims=True)
    cross = (a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]).sum(1)
    return np.arctan2(cross, (a * b).sum(-1).sum(1)), flow[..., :2].mean(axis=1)


def action_features(observation: pcpolicy.Observation, actions: list[pcpolicy.Action], legs: tuple[str, ...],
                    motion_scale_m: float) -> np.ndarray:
    """Returns (K, N_FEATURES) candidate_features of `actions` (pcpolicy.Action, legs named in `legs`) at one
    observation."""
    if not actions:
        raise ValueError("no candidates to rank")
    unknown = [a.leg for a in actions if a.leg not in legs]
    if unknown:
        raise ValueError(f"candidates name legs {unknown} not in {legs}")
    return candidate_features(
        observation.object_points[None], observation.goal_flow[None], np.array([[a.point_index for a in actions]]),
        np.stack([a.motion for a in actions])[None], np.array([[legs.index(a.leg) for a in actions]]),
        motion_scale_m=motion_scale_m)[0]


class CandidateRanker(nn.Module):
    """An MLP from candidate_features to predicted one-step progress (units of PROGRESS_SCALE_M)."""

    def __init__(self, width: int = 64, n_features: int = N_FEATURES, provenance: dict | None = None):
        super().__init__()
        if width < 1 or n_features != N_FEATURES:
            raise ValueError(f"need width >= 1 and {N_FEATURES} features, got {width}, {n_features}")
        self.width = int(width)
        self.provenance = dict(provenance or {})
        self.net = nn.Sequential(nn.Linear(n_features, width), nn.ReLU(), nn.Linear(width, width), nn.ReLU(),
                                 nn.Linear(width, 1))

    def forward(self, features: torch.Tensor) -> torch.Tensor:
        """(..., K, N_FEATURES) -> (..., K) predicted progress."""
        return self.net(features).squeeze(-1)

    @torch.no_grad()
    def progress_cm(self, features: np.ndarray) -> np.ndarray:
        """Returns (K,) predicted one-step progress (cm) from (K, N_FEATURES) features (action_features)."""
        return 100 * PROGRESS_SCALE_M * self(torch.as_tensor(features)).numpy()

    def predicted_progress_cm(self, observation: pcpolicy.Observation, actions: list[pcpolicy.Action],
                              legs: tuple[str, ...], motion_scale_m: float) -> np.ndarray:
        """Returns (K,) predicted one-step progress (cm) of `actions` at `observation`."""
        return self.progress_cm(action_features(observation, actions, legs, motion_scale_m))

    def save(self, path: Path | str) -> None:
        """Writes this ranker to `path` as an ensemble of one (save_rankers)."""
        save_rankers(path, [self])

    @classmethod
    def load(cls, path: Path | str) -> CandidateRanker:
        """Returns the one ranker saved at `path`; ValueError for an ensemble of several or another kind of file."""
        members = load_rankers(path)
        if len(members) != 1:
            raise ValueError(f"{path} holds an ensemble of {len(members)} rankers; load it with load_rankers")
        return members[0]


class RankedChoice(pcpolicy.PointCloudPolicy):
    """Acts with the candidate of `proposer` (what lookahead_candidates reads: the acting policy without the
    reachability filter) that `rankers` (one CandidateRanker or an ensemble) rank best, in the LegManipEnv `env` it
    acts in: the proposer's own pick unless another candidate's cautious score (the members' mean predicted progress
    minus `caution` times their spread) beats the pick's mean by more than `gate_cm` (choose)."""

    def __init__(self, proposer, env, rankers, *, n_pairs: int = 6, gate_cm: float = 0.0, caution: float = 1.0):
        self.rankers = as_rankers(rankers)
        if not gate_cm >= 0 or n_pairs < 1 or not caution >= 0:
            raise ValueError(f"need gate_cm >= 0, n_pairs >= 1 and caution >= 0, got {gate_cm}, {n_pairs}, {caution}")
        self.proposer, self.env = proposer, env
        self.legs = proposer.legs
        self.n_pairs, self.gate_cm, self.caution = int(n_pairs), float(gate_cm), float(caution)
        self.acts = 0  # choices made
        self.overrides = 0  # choices other than the proposer's own pick

    def act(self, observation) -> pcpolicy.Action:
        """The best-ranked of the proposer's candidates at the env's current observation."""
        obs = pcpolicy.Observation.from_dict(observation) if isinstance(observation, dict) else observation
        if not np.array_equal(obs.object_points, self.env.observation.object_points):
            raise ValueError("RankedChoice ranks the env's current state; the observation given is another one")
        candidates = lookahead_candidates(self.env, self.proposer, n_pairs=self.n_pairs)
        k = choose(self.rankers, obs, candidates, self.env.config.legs, self.env.executor_config.motion_scale_m,
                   gate_cm=self.gate_cm, caution=self.caution)
        self.acts += 1
        self.overrides += int(k > 0)
        return candidates[k]

    def stats(self) -> dict:
        """Returns how many choices it made, how many overrode the proposer's pick, and its settings."""
        return {"acts": self.acts, "overrides": self.overrides, "gate_cm": self.gate_cm, "caution": self.caution,
                "members": len(self.rankers), "pairs": self.n_pairs}


def as_rankers(rankers) -> list[CandidateRanker]:
    """Returns `rankers` (a CandidateRanker or a sequence of them) as a non-empty list."""
    members = [rankers] if isinstance(rankers, CandidateRanker) else list(rankers)
    if not members or not all(isinstance(r, CandidateRanker) for r in members):
        raise ValueError(f"need one or more CandidateRankers, got {rankers!r}")
    return members


def cautious_pick(predicted: np.ndarray, gate_cm: float = 0.0, caution: float = 1.0) -> np.ndarray:
    """Returns, for (M, ..., K) predicted progress (cm) of M members, the index (...) of the candidate to act with:
    the one with the best mean minus `caution` times the members' spread where that beats candidate 0's (the
    policy's pick) mean by more than `gate_cm`, else 0."""
    mean, spread = predicted.mean(axis=0), predicted.std(axis=0)
    lower = mean - caution * spread
    best = lower.argmax(axis=-1)
    beats = np.take_along_axis(lower, best[..., None], axis=-1)[..., 0] > mean[..., 0] + gate_cm
    return np.where(beats & (best > 0), best, 0)


def choose(rankers, observation, candidates, legs, motion_scale_m: float, *, gate_cm: float = 0.0,
           caution: float = 1.0) -> int:
    """Returns the index of the candidate to act with at `observation` (cautious_pick over `rankers`)."""
    features = action_features(observation, candidates, legs, motion_scale_m)  # once for every member
    predicted = np.stack([r.progress_cm(features) for r in as_rankers(rankers)])
    if not np.isfinite(predicted).all():
        raise ValueError(f"the ranker predicted non-finite progress {predicted}")
    return int(cautious_pick(predicted, gate_cm, caution))


def save_rankers(path: Path | str, rankers) -> None:
    """Writes one ranker or an ensemble (weights, widths, provenance) to `path`."""
    members = as_rankers(rankers)
    torch.save({"kind": "legmanip.CandidateRankers", "members": [
        {"width": r.width, "state": r.state_dict(), "provenance": r.provenance} for r in members]}, path)


def load_rankers(path: Path | str) -> list[CandidateRanker]:
    """Returns the ranker or ensemble saved at `path` (save_rankers; also the one-ranker files of legmanip 0.1.36
    and before) as a list; ValueError for a file that holds something else."""
    saved = torch.load(path, weights_only=False)
    kind = saved.get("kind") if isinstance(saved, dict) else None
    if kind == "legmanip.CandidateRanker":  # the single-ranker kind that CandidateRanker.save wrote until 0.1.36
        saved = {"kind": "legmanip.CandidateRankers", "members": [saved]}
    if kind not in ("legmanip.CandidateRanker", "legmanip.CandidateRankers") or not saved.get("members"):
        raise ValueError(f"{path} is not a legmanip CandidateRanker file")
    members = []
    for member in saved["members"]:
        ranker = CandidateRanker(member["width"], provenance=member["provenance"])
        ranker.load_state_dict(member["state"])
        members.append(ranker.eval())
    return members


# Labels


def collect_labels(env, proposer, n: int, seed: int, *, rankers=None, caution: float = 1.0, n_pairs: int = 6,
                   out: Path | str | None = None, progress: bool = False, jitter_runs: int = 0) -> tuple[dict, list]:
    """Returns the lookahead's labels (DATA_KEYS arrays; every candidate's flow after one step, each outcome's
    number of next candidates, 1 being a dead end; and the motion scale) and the episodes' outcomes, over `n`
    episodes of `env` (episode i as `legmanip eval --seed seed` draws it). The episodes go on from the choice of
    `rankers` (one or an ensemble, with `caution`: choose; DAgger), or where none is given from the policy's own
    pick; so the outcomes are the deployable chooser's. The labels also hold the goal tilt before each step and
    after each candidate (TILT_KEYS, deg), for a flip penalty, and with `jitter_runs` each candidate's outcomes over
    that many more runs with its push jittered (JITTER_KEYS; lookahead.jittered), for a robust fit. `out`: an .npz
    written after every episode, so that a stopped run keeps what it finished."""
    keys = DATA_KEYS + TILT_KEYS + (JITTER_KEYS if jitter_runs else ())
    rows = {key: [] for key in keys}
    width = n_pairs + 1

    def advance(current, candidates):
        if rankers is None:
            return 0
        return choose(rankers, current.observation, candidates, env.config.legs, env.executor_config.motion_scale_m,
                      caution=caution)

    def record(step):
        if len(step.candidates) < 2:
            return  # a dead end: nothing to rank
        pad = width - len(step.candidates)
        obs = step.observation
        rows["object_points"].append(obs.object_points.astype(np.float32))
        rows["goal_flow"].append(obs.goal_flow.astype(np.float32))
        rows["flow_before"].append(step.flow_before_m)
        rows["cand_leg"].append([env.config.legs.index(a.leg) for a in step.candidates] + [0] * pad)
        rows["cand_point"].append([a.point_index for a in step.candidates] + [0] * pad)
        rows["cand_motion"].append(np.concatenate([np.stack([a.motion for a in step.candidates]),
                                                   np.zeros((pad, 3))]).astype(np.float32))
        rows["cand_flow"].append(list(step.flows_m) + [np.nan] * pad)
        rows["cand_valid"].append([True] * len(step.candidates) + [False] * pad)
        rows["cand_next_options"].append(list(step.next_options) + [0] * pad)
        rows["tilt_before"].append(step.tilt_before_deg)
        rows["cand_tilt"].append(list(step.tilts_deg) + [np.nan] * pad)
        if jitter_runs:
            rows["cand_jitter_flow"].append(list(step.jitter_flows_m) + [[np.nan] * jitter_runs] * pad)
            rows["cand_jitter_tilt"].append(list(step.jitter_tilts_deg) + [[np.nan] * jitter_runs] * pad)
        rows["episode"].append(step.episode)
        rows["object"].append(step.object_name)

    def stacked():
        return {key: np.asarray(value) for key, value in rows.items()} | {
            "motion_scale_m": np.float64(env.executor_config.motion_scale_m)}

    def save(_outcome):
        if out is not None and rows["episode"]:
            np.savez_compressed(out, **stacked())

    outcomes, _ = run_lookahead_episodes(env, proposer, n, seed, n_pairs=n_pairs, progress=progress,
                                         on_step=record, choose=advance, next_options=True, on_episode=save,
                                         jitter_runs=jitter_runs, jitter_seed=seed)
    if not rows["episode"]:
        raise ValueError("the episodes gave no state with two or more candidates to label")
    return stacked(), outcomes


def load_labels(paths: list[Path | str]) -> dict:
    """Returns the labels of several `collect` files stacked, episodes numbered apart per file; the jittered runs
    (JITTER_KEYS) only where every file has as many per candidate."""
    if not paths:
        raise ValueError("no label files given")
    parts = []
    for j, path in enumerate(paths):
        with np.load(path) as part:
            missing = [key for key in DATA_KEYS if key not in part]
            if missing:
                raise ValueError(f"{path} lacks {missing}: not a `legmanip rerank collect` file")
            data = {key: part[key] for key in DATA_KEYS}
            states, width = data["cand_flow"].shape
            data["tilt_before"] = part["tilt_before"] if "tilt_before" in part else np.full(states, np.nan)
            data["cand_tilt"] = part["cand_tilt"] if "cand_tilt" in part else np.full((states, width), np.nan)
            data |= {key: part[key] for key in JITTER_KEYS if key in part}
            scale = float(part["motion_scale_m"]) if "motion_scale_m" in part else None
        if scale is None or (parts and scale != parts[0][1]):
            raise ValueError(f"{path}: motion scale {scale} m, expected one scale for all files")
        data["episode"] = data["episode"] + 1_000_000 * j
        parts.append((data, scale))
    keys = DATA_KEYS + TILT_KEYS
    runs = {p["cand_jitter_flow"].shape[2] if "cand_jitter_flow" in p else 0 for p, _ in parts}
    if len(runs) == 1 and runs != {0}:  # every file has jittered runs, as many per candidate
        keys += JITTER_KEYS
    return {key: np.concatenate([p[key] for p, _ in parts]) for key in keys} | {"motion_scale_m": parts[0][1]}


# Fit


def fit_ranker(labels: dict, *, epochs: int = 60, win_bonus_m: float = 0.10,
               success_flow_m: float = 0.03, dead_end_m: float = 0.0, flip_penalty_m: float = 0.0, width: int = 64,
               seed: int = 0, rows: np.ndarray | None = None, robust: bool = False) -> CandidateRanker:
    """Returns a ranker fitted listwise (softmax over each state's candidates) to one-step progress, plus
    `win_bonus_m` for a candidate that wins (flow after below `success_flow_m`), minus `dead_end_m` for one
    that leaves no reachable candidate and minus `flip_penalty_m` for one whose goal still tilts the object by more
    than FLIP_TILT_DEG (plus it where the state's did: progress in flow + penalty while unflipped), over the states
    `rows` of `labels` (load_labels; default all). `robust`: each candidate's target is the mean of these over its
    run as proposed and its jittered runs (JITTER_KEYS), so that a knife-edge outcome counts as what it is on
    average."""
    if epochs < 1:
        raise ValueError(f"epochs must be >= 1, got {epochs}")
    target, valid = _targets(labels, win_bonus_m, success_flow_m, dead_end_m, flip_penalty_m, robust)
    x = torch.as_tensor(candidate_features(labels["object_points"], labels["goal_flow"], labels["cand_point"],
                                           labels["cand_motion"], labels["cand_leg"],
                                           motion_scale_m=labels["motion_scale_m"]))
    y, mask = torch.as_tensor(target, dtype=torch.float32), torch.as_tensor(valid)
    rows = np.arange(len(valid)) if rows is None else np.asarray(rows)
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    ranker = CandidateRanker(width, provenance={"win_bonus_m": win_bonus_m, "dead_end_m": dead_end_m,
                                                "flip_penalty_m": flip_penalty_m, "robust": robust,
                                                "epochs": epochs, "states": int(len(rows)), "seed": seed,
                                                "motion_scale_m": float(labels["motion_scale_m"])})
    optimiser = torch.optim.Adam(ranker.parameters(), lr=1e-3, weight_decay=1e-4)
    temperature = LIST_TEMPERATURE_M / PROGRESS_SCALE_M
    never = torch.tensor(-1e9)
    for _ in range(epochs):
        order = rng.permutation(rows)
        for start in range(0, len(order), 32):
            batch = order[start:start + 32]
            logits = torch.where(mask[batch], ranker(x[batch]) / temperature, never)
            goal = torch.softmax(torch.where(mask[batch], y[batch] / temperature, never), dim=1)
            loss = -(goal * torch.log_softmax(logits, dim=1)).sum(1).mean()
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
    return ranker.eval()


def _unflipped(tilts_deg: np.ndarray, valid: np.ndarray) -> np.ndarray:
    """Returns where each valid entry of `tilts_deg` (goal tilts, deg) is above FLIP_TILT_DEG (False elsewhere);
    ValueError where a valid entry is missing, as in files collected before legmanip 0.1.36."""
    if not np.isfinite(tilts_deg[valid]).all():
        raise ValueError("a flip penalty needs goal tilts for every state and candidate; these labels lack some "
                         "(files collected before legmanip 0.1.36)")
    return np.where(valid, tilts_deg, 0.0) > FLIP_TILT_DEG


def _targets(labels, win_bonus_m, success_flow_m, dead_end_m, flip_penalty_m=0.0, robust=False):
    valid = labels["cand_valid"].astype(bool)
    if not (np.isfinite(flip_penalty_m) and flip_penalty_m >= 0):
        raise ValueError(f"flip_penalty_m must be finite and >= 0 (m), got {flip_penalty_m}")
    runs = [(labels["cand_flow"], labels.get("cand_tilt"))]  # tilts read only with a flip penalty
    if robust:
        if "cand_jitter_flow" not in labels:
            raise ValueError("a robust fit needs jittered runs of every candidate (legmanip rerank collect "
                             "--jitter-runs K, as many in every file); these labels lack them")
        runs += [(labels["cand_jitter_flow"][..., r], labels["cand_jitter_tilt"][..., r])
                 for r in range(labels["cand_jitter_flow"].shape[2])]
    before = _unflipped(labels["tilt_before"][:, None], np.ones((len(valid), 1), dtype=bool)) if flip_penalty_m \
        else None
    dead_end = (labels["cand_next_options"] == 1) * dead_end_m
    targets = []
    for flows, tilts in runs:
        flow = np.where(valid, flows, np.nan)
        if not np.isfinite(flow[valid]).all():
            raise ValueError("labels hold non-finite flows for valid candidates")
        flip = flip_penalty_m * (before.astype(float) - _unflipped(tilts, valid)) if flip_penalty_m else 0.0
        wins = valid & (np.nan_to_num(flow, nan=np.inf) < success_flow_m)
        targets.append((labels["flow_before"][:, None] - flow + flip + wins * win_bonus_m - dead_end)
                       / PROGRESS_SCALE_M)
    return np.nan_to_num(np.mean(targets, axis=0)), valid


def ranking_report(rankers, labels: dict, rows: np.ndarray, *, caution: float = 1.0,
                   success_flow_m: float = 0.03, flip_penalty_m: float = 0.0) -> dict:
    """Returns, over the states `rows`: the mean one-step regret (cm of flow, plus `flip_penalty_m` where an outcome
    is not yet flipped, against the best candidate) of the policy's own pick and of the rankers' (cautious_pick),
    where some candidate wins how often each picks a winner, and how often the rankers override the pick."""
    valid = labels["cand_valid"][rows].astype(bool)
    flow = np.where(valid, labels["cand_flow"][rows], np.inf)
    if flip_penalty_m:
        flow = flow + flip_penalty_m * _unflipped(labels["cand_tilt"][rows], valid)
    features = torch.as_tensor(candidate_features(
        labels["object_points"][rows], labels["goal_flow"][rows], labels["cand_point"][rows],
        labels["cand_motion"][rows], labels["cand_leg"][rows], motion_scale_m=labels["motion_scale_m"]))
    with torch.no_grad():
        predicted = np.stack([np.where(valid, r(features).numpy(), -1e6) for r in as_rankers(rankers)])
    pick = cautious_pick(predicted, caution=caution)
    picked = flow[np.arange(len(rows)), pick]
    best = flow.min(axis=1)
    winnable = best < success_flow_m  # a win is never penalised: its goal face is up
    return {"states": int(len(rows)), "regret_own_cm": round(100 * float(np.mean(flow[:, 0] - best)), 3),
            "regret_ranker_cm": round(100 * float(np.mean(picked - best)), 3),
            "overrides": round(float(np.mean(pick > 0)), 3), "winnable": int(winnable.sum()),
            "wins_own": round(float(np.mean(flow[winnable, 0] < success_flow_m)), 3) if winnable.any() else None,
            "wins_ranker": round(float(np.mean(picked[winnable] < success_flow_m)), 3) if winnable.any() else None}


def held_out_object_folds(objects: np.ndarray, folds: int = 3, fraction: float = 1 / 6, seed: int = 0):
    """Yields (fit rows, held rows, held names): `folds` draws of `fraction` of the base object names (a squashed
    variant goes with its object)."""
    base = np.array([name.split(" (")[0] for name in objects])
    names = np.unique(base)
    if len(names) < 2:
        raise ValueError(f"need two or more objects to hold some out, got {names.tolist()}")
    rng = np.random.default_rng(seed)
    for _ in range(folds):
        held = rng.choice(names, size=max(1, int(round(len(names) * fraction))), replace=False)
        mask = np.isin(base, held)
        yield np.flatnonzero(~mask), np.flatnonzero(mask), sorted(held.tolist())


# Command line


def main(argv: list[str] | None = None) -> int:
    """Collects lookahead labels or fits a ranker to them."""
    parser = argparse.ArgumentParser(prog="legmanip rerank", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    jobs = parser.add_subparsers(dest="job", required=True)
    collect = jobs.add_parser("collect", help="label every candidate by the lookahead (training objects)")
    collect.add_argument("--task", required=True)
    collect.add_argument("--fidelity", default="full", choices=("full", "proxy"))
    collect.add_argument("--episodes", type=int, default=80)
    collect.add_argument("--seed", type=int, required=True)
    collect.add_argument("--split", default="train", choices=("train", "test"))
    collect.add_argument("--task-set", action="append", default=None, metavar="NAME=VALUE")
    collect.add_argument("--ranker", type=Path, default=None,
                         help="go on from this ranker's (or ensemble's) choice (DAgger)")
    collect.add_argument("--caution", type=float, default=1.0, help="with an ensemble: spreads taken off")
    collect.add_argument("--pairs", type=int, default=6)
    collect.add_argument("--jitter-runs", type=int, default=0,
                         help="also run each candidate K more times with its push jittered (for fit --robust)")
    collect.add_argument("--out", type=Path, required=True, help="the labels (.npz)")
    collect.add_argument("--progress", action="store_true")
    fit = jobs.add_parser("fit", help="fit a ranker to collected labels; report held-out-object folds")
    fit.add_argument("--data", type=Path, nargs="+", required=True)
    fit.add_argument("--epochs", type=int, default=60)
    fit.add_argument("--win-bonus", type=float, default=0.10, help="m of progress added to a winning candidate")
    fit.add_argument("--dead-end", type=float, default=0.0, help="m taken off one that leaves nothing reachable")
    fit.add_argument("--flip-penalty", type=float, default=0.0,
                     help="m taken off one whose goal still tilts the object by more than 45 deg (box-flip-push)")
    fit.add_argument("--robust", action="store_true",
                     help="fit to each candidate's mean over its jittered runs too (labels from collect --jitter-runs)")
    fit.add_argument("--width", type=int, default=64)
    fit.add_argument("--members", type=int, default=5, help="ensemble members (seeds 0..K-1)")
    fit.add_argument("--caution", type=float, default=1.0, help="spreads taken off in the folds' report")
    fit.add_argument("--folds", type=int, default=3, help="held-out-object folds to report (0: none)")
    fit.add_argument("--out", type=Path, required=True)
    args = parser.parse_args(argv)
    if args.job == "fit":
        if args.epochs < 1 or args.width < 1 or args.folds < 0 or args.members < 1 or not args.caution >= 0 \
                or not args.flip_penalty >= 0:
            parser.error(f"need --epochs, --width, --members >= 1 and --folds, --caution, --flip-penalty >= 0, got "
                         f"{args.epochs}, {args.width}, {args.members}, {args.folds}, {args.caution}, "
                         f"{args.flip_penalty}")
        labels = load_labels(args.data)
        report = {"data": [str(p) for p in args.data], "states": int(len(labels["episode"])), "folds": []}

        def ensemble(rows=None):
            return [fit_ranker(labels, epochs=args.epochs, win_bonus_m=args.win_bonus, dead_end_m=args.dead_end,
                               flip_penalty_m=args.flip_penalty, width=args.width, seed=seed, rows=rows,
                               robust=args.robust)
                    for seed in range(args.members)]

        for fit_rows, held_rows, held in held_out_object_folds(labels["object"], args.folds) if args.folds else ():
            report["folds"].append({"held_objects": held, **ranking_report(
                ensemble(fit_rows), labels, held_rows, caution=args.caution, flip_penalty_m=args.flip_penalty)})
            print(json.dumps(report["folds"][-1]), file=sys.stderr, flush=True)
        members = ensemble()
        for member in members:
            member.provenance |= {"data": report["data"], "held_out_object_folds": report["folds"]}
        save_rankers(args.out, members)
        print(json.dumps(report | {"fit": ranking_report(members, labels, np.arange(report["states"]),
                                                           caution=args.caution, flip_penalty_m=args.flip_penalty)}))
        return 0
    from legmanip.env import EnvConfig, LegManipEnv
    from legmanip.evaluate import acting_stack, bundled_acting_settings, bundled_checkpoint, make_policy
    from legmanip.tasks import parse_task_overrides

    if args.episodes < 1 or args.pairs < 1 or args.jitter_runs < 0:
        parser.error(f"--episodes and --pairs must be >= 1 and --jitter-runs >= 0, got {args.episodes}, {args.pairs}, "
                     f"{args.jitter_runs}")
    try:
        task_set = parse_task_overrides(args.task_set)
    except ValueError as error:
        parser.error(str(error))
    checkpoint = bundled_checkpoint(args.task, "ours")
    executor_overrides, tip_shield = bundled_acting_settings(checkpoint)
    env = LegManipEnv(EnvConfig(task=args.task, fidelity=args.fidelity, legs=("FL", "FR"),
                                task_overrides=(("object_split", args.split),) + task_set,
                                executor_overrides=executor_overrides))
    policy = make_policy("ours", args.task, checkpoint, args.seed, env.executor_config.motion_scale_m)
    proposer = acting_stack(policy, "ours", env, tip_shield=tip_shield, reach_filter=False).policy
    rankers = load_rankers(args.ranker) if args.ranker else None
    labels, outcomes = collect_labels(env, proposer, args.episodes, args.seed, rankers=rankers, caution=args.caution,
                                      n_pairs=args.pairs, out=args.out, progress=args.progress,
                                      jitter_runs=args.jitter_runs)
    env.close()
    print(json.dumps({"states": int(len(labels["episode"])), "episodes": len(outcomes),
                      "successes": int(sum(o.success for o in outcomes)), "out": str(args.out)}))
    return 0

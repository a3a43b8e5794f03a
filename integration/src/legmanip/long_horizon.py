"""`legmanip long-push`: move a box to a distant goal by repeated pushes and walks (paper, "Moving the
object to a distant goal", Table 1).

The manipulation policy only knows close goals, so each cycle gives it a sub-goal at most
`LongPushConfig.subgoal_step_m` ahead of the object along the line to the final goal. The whole robot runs
under legctl's FSM (full fidelity): QP Stand -> COM Shift -> Manipulation -> Post-Act COM Shift, and
Walking whenever the object's next contact would be out of the front leg's reach.

One cycle:

```
observe (legsim head camera -> object/background clouds -> pose source -> object pose estimate)
  object too far ahead / aside of the FL foot, or the last contact was unreachable
     -> walk_to(pose behind the object, facing the final goal) -> run the FSM until walk "done" -> observe
  goal flow toward the sub-goal -> policy Action -> FullExecutor primitive -> object settles
```

The episode ends at success (mean flow to the final goal < 3 cm; the final goal keeps the start
orientation), a fall, a lateral (y) error beyond 20 cm, or after 20 primitives (the paper's failure rule).

Usage:

```bash
legmanip long-push --distance 1.0 --episodes 5 --seed 0 [--method planning | --method ours --checkpoint P.pt]
                   [--pose-source registration:icp] [--sim pybullet] [--log] [--out runs/long_push.json]
```
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import legsim
import pcpolicy
from legctl.state import wrap_angle
from legmanip import evaluate
from legmanip.executor import ExecutorConfig, FullExecutor, walk_to
from legmanip.flow import mean_flow
from legmanip.geometry import invert, stand_pose_for, yaw_of
from legmanip.methods import METHODS
from legmanip.perception import (
    PerceptionConfig,
    PerceptionError,
    make_pose_source,
    observation_flow,
    split_clouds,
)
from legmanip.scene import EpisodeScene, build_episode_scene
from legmanip.tasks import SUCCESS_MEAN_FLOW_M, Episode, TaskConfig, sample_episode, task_config, with_overrides

POLICY_TASK = "box-push-random"  # the close-goal task whose policy is reused for the sub-goals


@dataclass(frozen=True, kw_only=True)
class LongPushConfig:
    """One long-horizon push experiment (m, s, rad, kg; base frame x forward, y left)."""

    distance_m: float = 1.0  # final goal: this far ahead of the object's start, along the robot's heading
    box_size: tuple[float, float, float] = (0.08, 0.08, 0.06)
    box_mass_kg: float = 0.25
    friction: float = 0.5
    subgoal_step_m: float = 0.10  # the policy is shown a goal at most this far ahead (paper: 10 cm)
    # Where the walk puts the object in the base frame: in front of the FL foot, as in the short tasks.
    object_xy_base: tuple[float, float] = (0.36, 0.11)
    # The object is "in reach" while its centre stays within these bounds of object_xy_base (base frame).
    reach_ahead_m: float = 0.045  # further ahead than this -> walk (the next contact would be out of reach)
    reach_behind_m: float = 0.06  # closer than this -> walk back (the foot cannot get behind the object)
    reach_lateral_m: float = 0.04  # further aside than this -> walk sideways
    reach_yaw_rad: float = 0.25  # robot heading this far off the line to the goal -> walk to turn
    max_steps: int = 20  # paper: fail beyond 20 manipulation steps
    max_y_error_m: float = 0.20  # paper: fail beyond 20 cm lateral error
    max_walks: int = 40
    success_mean_flow_m: float = SUCCESS_MEAN_FLOW_M
    walk_settle_s: float = 0.3  # QP stand after a walk before the camera looks
    sim: str = "mujoco"
    camera_noise: bool = True
    pose_source: str = "ground_truth"  # or "registration[:<ptreg method>]"
    perception: PerceptionConfig = dataclasses.field(default_factory=PerceptionConfig)
    executor: ExecutorConfig = dataclasses.field(default_factory=ExecutorConfig)

    def __post_init__(self):
        if not (np.isfinite(self.distance_m) and self.distance_m > 0):
            raise ValueError(f"distance_m must be a positive number, got {self.distance_m}")
        if len(self.box_size) != 3 or not all(np.isfinite(s) and s > 0 for s in self.box_size):
            raise ValueError(f"box_size must be three positive extents (m), got {self.box_size}")
        if not (0 < self.subgoal_step_m <= 0.2):
            raise ValueError(f"subgoal_step_m must be in (0, 0.2] m (the policy's close goals), "
                             f"got {self.subgoal_step_m}")
        if self.max_steps < 1:
            raise ValueError(f"max_steps must be >= 1, got {self.max_steps}")
        if self.sim not in ("mujoco", "pybullet"):
            raise ValueError(f"unknown sim {self.sim!r}; expected 'mujoco' or 'pybullet'")

    def task(self) -> TaskConfig:
        """Returns the short-task configuration that draws this experiment's episodes (box fixed in size)."""
        length, width, height = self.box_size
        return with_overrides(task_config(
            "box-push-fixed", max_steps=self.max_steps,
            fixed_goal_xy=(self.distance_m, 0.0), box_length=(length, length), box_width=(width, width),
            box_height=(height, height), box_mass_kg=(self.box_mass_kg, self.box_mass_kg),
            object_friction=self.friction, object_xy=self.object_xy_base,
            success_mean_flow_m=self.success_mean_flow_m), name="long-push")


@dataclass(frozen=True, kw_only=True)
class CycleRecord:
    """One observation-decision of the loop, for the episode's log."""

    kind: str  # "push" or "walk"
    object_xy_world: tuple[float, float]
    final_flow_m: float
    detail: dict


@dataclass(frozen=True, kw_only=True)
class LongPushOutcome:
    """How one long-horizon episode ended (ground-truth measures from the simulator)."""

    index: int
    success: bool
    steps: int  # manipulation primitives commanded (unreachable ones included)
    walks: int
    falls: int
    unreachable: int
    final_flow_m: float  # mean flow to the final goal, m
    final_y_error_m: float  # |lateral offset| of the object centre from the final goal, goal-line frame, m
    final_x_error_m: float  # remaining distance along the line (+: short of the goal), m
    start_distance_m: float  # object centre to final goal at the start, m
    reason: str
    sim_time_s: float
    wall_s: float
    log: tuple[CycleRecord, ...] = ()

    def summary(self, with_log: bool = False) -> dict:
        """Returns the outcome as plain data; the per-cycle log only when `with_log`."""
        fields = {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.name != "log"}
        fields = {k: (round(v, 5) if isinstance(v, float) else v) for k, v in fields.items()}
        if with_log:
            fields["log"] = [dataclasses.asdict(record) for record in self.log]
        return fields


@dataclass(frozen=True, kw_only=True)
class ObjectEstimate:
    """What one camera frame says: the clouds and the object's pose (world, from the pose source)."""

    object_points: np.ndarray  # (n_object, 3) float32, base frame
    background_points: np.ndarray  # (n_background, 3) float32, base frame
    pose_world: np.ndarray  # (4, 4) T_world_object estimated


# --------------------------------------------------------------------------------------------------- geometry
def goal_line_errors(object_pose: np.ndarray, goal_pose: np.ndarray, heading_rad: float) -> tuple[float, float]:
    """Returns (x, y) of the goal minus the object centre in the goal line's frame (m).

    Args:
      object_pose: (4, 4) T_world_object.
      goal_pose: (4, 4) T_world_goal.
      heading_rad: the direction of the push line in the world (rad); y is to its left.
    """
    delta = goal_pose[:2, 3] - object_pose[:2, 3]
    c, s = np.cos(heading_rad), np.sin(heading_rad)
    return float(c * delta[0] + s * delta[1]), float(-s * delta[0] + c * delta[1])


def subgoal_pose(object_pose: np.ndarray, goal_pose: np.ndarray, step_m: float) -> np.ndarray:
    """Returns a (4, 4) world pose at most `step_m` from the object toward the goal, in the goal's orientation.

    Args:
      object_pose: (4, 4) T_world_object now (estimated).
      goal_pose: (4, 4) T_world_goal (final).
      step_m: the largest horizontal displacement the sub-goal asks for (m).
    """
    delta = goal_pose[:2, 3] - object_pose[:2, 3]
    distance = float(np.linalg.norm(delta))
    sub = goal_pose.copy()
    if distance > step_m:
        sub[:2, 3] = object_pose[:2, 3] + delta / distance * step_m
    return sub


def approach_pose(object_pose: np.ndarray, goal_pose: np.ndarray, line_heading_rad: float,
                  object_xy_base: tuple[float, float], turn_min_distance_m: float = 0.15) -> tuple[float, float, float]:
    """Returns the walk target (x, y, yaw) in the world that puts the object at `object_xy_base`.

    The robot faces the final goal from the object (or the push line's heading once the goal is closer than
    `turn_min_distance_m`, where that direction is ill-defined).

    Args:
      object_pose: (4, 4) T_world_object (estimated).
      goal_pose: (4, 4) T_world_goal (final).
      line_heading_rad: heading of the push line (rad), used near the goal.
      object_xy_base: (2,) where the object should sit in the base frame after the walk (m).
    """
    delta = goal_pose[:2, 3] - object_pose[:2, 3]
    yaw = float(np.arctan2(delta[1], delta[0])) if np.linalg.norm(delta) > turn_min_distance_m else line_heading_rad
    return stand_pose_for(object_pose[:2, 3], yaw, object_xy_base)


# --------------------------------------------------------------------------------------------------- runner
class LongPushRunner:
    """Runs long-horizon push episodes at full fidelity with one policy."""

    def __init__(self, config: LongPushConfig, policy, *, pose_source=None, progress: bool = False):
        """`policy` has `act(pcpolicy.Observation) -> pcpolicy.Action`; `pose_source` as legmanip.perception."""
        self.config = config
        self.policy = policy
        self.pose_source = pose_source or make_pose_source(config.pose_source)
        if getattr(self.pose_source, "name", "") == "tracking":
            # long-push registers near its own last estimate already (_observe), on moved references
            raise ValueError("long-push tracks the object itself; use pose source 'registration[:<ptreg method>]'")
        self.executor = FullExecutor(config.executor)
        self.task = config.task()
        self.progress = progress

    def episode(self, index: int, seed: int) -> Episode:
        """Returns episode `index` of `seed` (robot/object start jitter; depends only on (seed, index))."""
        return sample_episode(self.task, np.random.default_rng([seed, index]), seed=seed)

    def run(self, index: int, seed: int) -> LongPushOutcome:
        """Runs one episode to success, a fall, the y-error limit or the step cap; returns its outcome."""
        started = time.perf_counter()
        config = self.config
        episode = self.episode(index, seed)
        rng = np.random.default_rng([seed, index, 1])
        scene = build_episode_scene(episode, self.task, config.sim, self.executor,
                                    seed=int(rng.integers(2**31)))
        try:
            return self._run_scene(scene, index, rng, started)
        finally:
            scene.close()

    # ------------------------------------------------------------------------------------------- the loop
    def _run_scene(self, scene: EpisodeScene, index: int, rng: np.random.Generator, started: float):
        config = self.config
        line_heading = float(scene.episode.robot_base_xy_yaw[2])
        start_distance = float(np.linalg.norm(scene.goal_pose[:2, 3] - scene.start_pose[:2, 3]))
        t0 = scene.sim.time
        steps = walks = falls = unreachable = 0
        log: list[CycleRecord] = []
        reference = scene.start_pose.copy()  # the last pose estimate: where registration looks first
        need_walk = ""  # why the next cycle must walk first ("" : it need not)
        just_walked = False
        walks_in_a_row = 0
        reason = "step cap"

        while True:
            true_pose = scene.object_pose()
            flow = mean_flow(scene.model_points, true_pose, scene.goal_pose)
            _, y_error = goal_line_errors(true_pose, scene.goal_pose, line_heading)
            if flow < config.success_mean_flow_m:
                reason = "success"
                break
            if abs(y_error) > config.max_y_error_m:
                reason = f"y-error {abs(y_error):.3f} m beyond {config.max_y_error_m} m"
                break
            if steps >= config.max_steps:
                reason = f"step cap ({config.max_steps}) reached"
                break

            # Look, unless the object is out of sight (then walk to where it was last seen)
            try:
                estimate = self._observe(scene, reference, rng)
                reference = estimate.pose_world
            except PerceptionError as error:
                if just_walked:  # walked to where it was last seen and still cannot see it
                    reason = f"lost sight of the object: {error}"
                    break
                estimate = None
                need_walk = "lost sight"

            reach = self._reach_check(scene, reference, line_heading)
            trigger = need_walk or reach["out_of_reach"]
            # Walk at most twice in a row: if two walks cannot bring the object into the reach box, push
            # anyway and let the controller say whether the contact is reachable (that costs a step).
            if trigger and walks_in_a_row < 2:
                if walks >= config.max_walks:
                    reason = f"walk cap ({config.max_walks}) reached"
                    break
                target = approach_pose(reference, scene.goal_pose, line_heading, config.object_xy_base)
                walk = walk_to(scene, target, config.walk_settle_s)
                walks += 1
                walks_in_a_row += 1
                cause = need_walk or reach["out_of_reach"]
                log.append(CycleRecord(kind="walk", object_xy_world=tuple(true_pose[:2, 3].round(4)),
                                       final_flow_m=round(flow, 5), detail={"trigger": cause, "before": reach} | walk))
                if walk["fell"]:
                    falls += 1
                    reason = "fell while walking"
                    break
                need_walk = ""
                just_walked = True
                continue
            if estimate is None:
                reason = "lost sight of the object"
                break
            walks_in_a_row = 0
            just_walked = False

            # Act toward the sub-goal
            sub = subgoal_pose(estimate.pose_world, scene.goal_pose, config.subgoal_step_m)
            base = scene.base_pose()
            relative_base = invert(base) @ sub @ invert(estimate.pose_world) @ base
            observation = pcpolicy.Observation(
                object_points=estimate.object_points, background_points=estimate.background_points,
                goal_flow=observation_flow(estimate.object_points, relative_base))
            action = self.policy.act(observation)
            contact = action.contact_point(observation).astype(np.float64)
            result = self.executor.execute(scene, action.leg, contact, np.asarray(action.motion, dtype=np.float64))
            steps += 1
            unreachable += int(result.unreachable)
            after = scene.object_pose()
            log.append(CycleRecord(kind="push", object_xy_world=tuple(true_pose[:2, 3].round(4)),
                                   final_flow_m=round(flow, 5),
                                   detail=result.summary() | {
                                       "moved_m": round(float(np.linalg.norm(after[:2, 3] - true_pose[:2, 3])), 4),
                                       "motion": np.round(action.motion, 3).tolist()}))
            if self.progress:
                print(f"  step {steps}: flow {flow:.3f} -> "
                      f"{mean_flow(scene.model_points, after, scene.goal_pose):.3f} m, leg {action.leg}, "
                      f"unreachable={result.unreachable}, walks so far {walks}", file=sys.stderr)
            if result.fell:
                falls += 1
                reason = "fell during a primitive"
                break
            # An unreachable contact: the robot is badly placed for this object; step closer.
            need_walk = "unreachable" if result.unreachable else ""

        final_pose = scene.object_pose()
        x_error, y_error = goal_line_errors(final_pose, scene.goal_pose, line_heading)
        final_flow = mean_flow(scene.model_points, final_pose, scene.goal_pose)
        return LongPushOutcome(
            index=index, success=reason == "success", steps=steps, walks=walks, falls=falls,
            unreachable=unreachable, final_flow_m=final_flow, final_y_error_m=abs(y_error),
            final_x_error_m=x_error, start_distance_m=start_distance, reason=reason,
            sim_time_s=scene.sim.time - t0, wall_s=time.perf_counter() - started, log=tuple(log))

    def _observe(self, scene: EpisodeScene, reference: np.ndarray, rng: np.random.Generator) -> ObjectEstimate:
        """Returns the clouds and the object's estimated world pose from one head-camera frame.

        The pose source measures T_reference_current; with the reference (the last estimate) close to the
        object, that is the close-goal regime the registration methods are built for.
        """
        config = self.config
        noise = legsim.DepthNoise(depth_std_m=0.002, dropout=0.01) if config.camera_noise else None
        frame = scene.sim.capture("head", noise=noise)
        perceived = split_clouds(frame, scene.object_name, config.perception, seed=int(rng.integers(2**31)))
        around_reference = dataclasses.replace(scene, goal_pose=reference)
        relative_base = self.pose_source.relative_goal_base(around_reference, perceived.raw_object_points)
        base = scene.base_pose()
        relative_world = base @ relative_base @ invert(base)  # T_reference_current, world
        return ObjectEstimate(object_points=perceived.object_points, background_points=perceived.background_points,
                              pose_world=invert(relative_world) @ reference)

    def _reach_check(self, scene: EpisodeScene, object_pose: np.ndarray, line_heading: float) -> dict:
        """Returns where the object sits relative to the FL foot's pushing spot, and whether it left reach.

        The result has `offset_xy` (m, base frame, from `object_xy_base`), `yaw_error_rad` (robot heading vs.
        the approach heading) and `out_of_reach`: "" while in reach, else "ahead", "behind", "aside" or "yaw".
        """
        config = self.config
        base = scene.base_pose()
        local = (invert(base) @ object_pose)[:3, 3]
        dx, dy = local[0] - config.object_xy_base[0], local[1] - config.object_xy_base[1]
        _, _, wanted_yaw = approach_pose(object_pose, scene.goal_pose, line_heading, config.object_xy_base)
        yaw_error = wrap_angle(wanted_yaw - yaw_of(base[:3, :3]))
        why = ("ahead" if dx > config.reach_ahead_m else "behind" if dx < -config.reach_behind_m
               else "aside" if abs(dy) > config.reach_lateral_m else "yaw" if abs(yaw_error) > config.reach_yaw_rad
               else "")
        return {"out_of_reach": why, "offset_xy": [round(float(dx), 4), round(float(dy), 4)],
                "yaw_error_rad": round(yaw_error, 4)}


# --------------------------------------------------------------------------------------------------- summary
def summarise(outcomes: list[LongPushOutcome], *, with_log: bool = False, **header) -> dict:
    """Returns the report JSON: per-episode outcomes and mean ± std of steps and y-error (Table 1).

    `steps`, `walks`, `final_y_error_m` and `final_flow_m` are per-episode means (the episode's own value
    when there is one), `success` is whether every episode succeeded, `falls` and `unreachable` are totals;
    the `*_std` figures are sample standard deviations over episodes (0 for one episode).
    """
    if not outcomes:
        raise ValueError("summarise needs at least one episode outcome")
    n = len(outcomes)
    ddof = 1 if n > 1 else 0

    def column(name: str) -> np.ndarray:
        return np.array([getattr(o, name) for o in outcomes], dtype=float)

    steps, walks, y_error, flows = column("steps"), column("walks"), column("final_y_error_m"), column("final_flow_m")
    return header | {
        "episodes": n,
        "success": bool(all(o.success for o in outcomes)),
        "success_rate": sum(o.success for o in outcomes) / n,
        "steps": float(steps.mean()),
        "steps_std": float(steps.std(ddof=ddof)),
        "walks": float(walks.mean()),
        "walks_std": float(walks.std(ddof=ddof)),
        "final_y_error_m": float(y_error.mean()),
        "final_y_error_std_m": float(y_error.std(ddof=ddof)),
        "final_flow_m": float(flows.mean()),
        "final_flow_std_m": float(flows.std(ddof=ddof)),
        "falls": int(sum(o.falls for o in outcomes)),
        "unreachable": int(sum(o.unreachable for o in outcomes)),
        "sim_time_s": float(sum(o.sim_time_s for o in outcomes)),
        "wall_s": float(sum(o.wall_s for o in outcomes)),
        "per_episode": [o.summary(with_log) for o in outcomes],
    }


def make_policy(method: str, checkpoint: str | Path | None, motion_scale_m: float, *, task: str = POLICY_TASK,
                seed: int = 0):
    """Returns the policy of a method, as `legmanip eval` builds it (legmanip.evaluate.make_policy).

    'planning' is pcpolicy.PlanningPolicy on the FL leg; 'ours' / 'ours-left-leg' a learned pcpolicy.Policy
    (from `checkpoint`, or the checkpoint shipped for `task`); 'flow' / 'random-location' the baselines
    built on a learned policy. Raises FileNotFoundError when a learned method has no checkpoint.
    """
    return evaluate.make_policy(method, task, checkpoint, seed, motion_scale_m)


def bundled_policy_executor(method: str, policy_task: str, checkpoint: str | Path | None) -> ExecutorConfig:
    """Returns the executor a long push runs `method` with: the defaults, with the executor settings of the bundled
    policy's record (`acts_with`) where a learned method loads the policy shipped for `policy_task`, as
    `legmanip eval` applies them. Raises ValueError for a bundled policy that acts under the tip shield, which a long
    push does not apply."""
    overrides, tip_shield = evaluate.bundled_acting_settings(
        evaluate.bundled_checkpoint_of_run(policy_task, method, checkpoint))
    if tip_shield:
        raise ValueError(f"the bundled {policy_task} {method} policy acts under the tip shield, which long-push "
                         "does not apply")
    return dataclasses.replace(ExecutorConfig(), **dict(overrides))


def run_long_push(config: LongPushConfig, policy, episodes: int = 1, seed: int = 0, *, pose_source=None,
                  progress: bool = False) -> list[LongPushOutcome]:
    """Returns the outcomes of `episodes` long-horizon pushes (episode i depends only on (seed, i))."""
    if episodes < 1:
        raise ValueError(f"episodes must be >= 1, got {episodes}")
    runner = LongPushRunner(config, policy, pose_source=pose_source, progress=progress)
    outcomes = []
    for i in range(episodes):
        outcome = runner.run(i, seed)
        outcomes.append(outcome)
        if progress:
            print(f"episode {i}: success={outcome.success} steps={outcome.steps} walks={outcome.walks} "
                  f"y-error={outcome.final_y_error_m:.3f} m flow={outcome.final_flow_m:.3f} m "
                  f"({outcome.reason}; {outcome.wall_s:.0f} s wall)", file=sys.stderr)
    return outcomes


def main(argv: list[str] | None = None) -> int:
    """Runs the long-horizon push experiment and prints (or writes) the JSON report."""
    parser = argparse.ArgumentParser(prog="legmanip long-push", description=__doc__.split("\n\n")[0])
    parser.add_argument("--distance", type=float, default=1.0, help="final goal distance ahead (m)")
    parser.add_argument("--box", type=float, nargs=3, default=(0.08, 0.08, 0.06), metavar=("X", "Y", "Z"),
                        help="box extents (m)")
    parser.add_argument("--mass", type=float, default=0.25, help="box mass (kg)")
    parser.add_argument("--subgoal-step", type=float, default=0.10, help="largest sub-goal displacement (m)")
    parser.add_argument("--max-steps", type=int, default=20, help="fail beyond this many primitives")
    parser.add_argument("--sim", default="mujoco", choices=("mujoco", "pybullet"))
    parser.add_argument("--method", default="planning", choices=METHODS,
                        help="planning (scripted), or a learned method (needs a checkpoint)")
    parser.add_argument("--checkpoint", default=None, help="a learned pcpolicy.Policy checkpoint (.pt)")
    parser.add_argument("--policy-task", default=POLICY_TASK,
                        help="the close-goal task whose shipped checkpoint a learned method loads")
    parser.add_argument("--pose-source", default="ground_truth",
                        help="'ground_truth' or 'registration[:<ptreg method>]'")
    parser.add_argument("--episodes", type=int, default=1)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--no-camera-noise", action="store_true")
    parser.add_argument("--log", action="store_true", help="include every push and walk in the JSON")
    parser.add_argument("--json", action="store_true", help="one-line JSON")
    parser.add_argument("--out", type=Path, default=None, help="also write the JSON here")
    parser.add_argument("--progress", action="store_true", help="per-step lines on stderr")
    args = parser.parse_args(argv)

    executor = bundled_policy_executor(args.method, args.policy_task, args.checkpoint)
    config = LongPushConfig(distance_m=args.distance, box_size=tuple(args.box), box_mass_kg=args.mass,
                            subgoal_step_m=args.subgoal_step, max_steps=args.max_steps, sim=args.sim,
                            pose_source=args.pose_source, camera_noise=not args.no_camera_noise, executor=executor)
    policy = make_policy(args.method, args.checkpoint, config.executor.motion_scale_m, task=args.policy_task,
                         seed=args.seed)
    method = args.method if not args.checkpoint else f"{args.method}:{Path(args.checkpoint).name}"
    outcomes = run_long_push(config, policy, args.episodes, args.seed, progress=args.progress)
    report = summarise(outcomes, with_log=args.log, distance_m=args.distance, box_size_m=list(args.box), sim=args.sim,
                       fidelity="full", method=method, pose_source=args.pose_source, seed=args.seed,
                       max_steps=args.max_steps, subgoal_step_m=args.subgoal_step,
                       executor=dataclasses.asdict(config.executor))
    evaluate.emit_json(report, compact=args.json, out=args.out)
    return 0


__all__ = [
    "LongPushConfig",
    "LongPushOutcome",
    "LongPushRunner",
    "approach_pose",
    "bundled_policy_executor",
    "goal_line_errors",
    "main",
    "make_policy",
    "run_long_push",
    "subgoal_pose",
    "summarise",
]

"""Gymnasium environments for the five tasks, speaking pcpolicy's observation and action spaces.

One step of the environment is one manipulation primitive (pre-contact, contact, push) executed by the
chosen fidelity's executor, then the object settles and the camera looks again. Seven steps an episode;
success is a mean flow under 3 cm (paper).
"""

from __future__ import annotations

import copy
import dataclasses
from dataclasses import dataclass, field

import gymnasium as gym
import numpy as np

import legsim
import pcpolicy
from legmanip.executor import ExecutorConfig, PrimitiveResult, make_executor, to_controller_state, walk_to
from legmanip.flow import mean_flow, residual_tilt_deg
from legmanip.geometry import invert, yaw_of
from legmanip.perception import (
    PerceptionConfig,
    PerceptionError,
    make_pose_source,
    observation_flow,
    split_clouds,
)
from legmanip.scene import EpisodeScene, build_episode_scene
from legmanip.tasks import TaskConfig, sample_episode, task_config
from legmanip.walk_plan import WALK_HEADINGS, WalkPlan, goal_facing_walk, kept_heading_stand
from pcpolicy import spaces as pc_spaces

START_PHASES = ("", "planning-flip", "policy-flip")
START_PHASE_STEPS = 2  # flip steps a start phase may take (in the session-14 probes the goal face came up at the first)
WALK_SETTLE_S = 0.3  # QP stand after a walk before the camera looks (as legmanip long-push)


@dataclass(frozen=True, kw_only=True)
class EnvConfig:
    """Everything that defines an environment instance."""

    task: str = "box-push-random"
    sim: str = "mujoco"
    fidelity: str = "proxy"  # "proxy" (trunk held) or "full" (whole robot under MPC)
    legs: tuple[str, ...] = ("FL",)
    perception: PerceptionConfig = field(default_factory=PerceptionConfig)
    executor: ExecutorConfig = field(default_factory=ExecutorConfig)
    camera_noise: bool = True
    unreachable_penalty: float = 0.05  # subtracted from the reward when the contact is out of reach
    fall_penalty: float = 1.0
    # Subtracted from the reward of every step that does not reach the goal; 0 is the paper's reward (minus the mean
    # flow). A cost per step makes crossing the success threshold worth more than the flow it removes, where the
    # paper's reward pays a push that ends at 3.1 cm nearly as much as one that ends at 2.9 cm and wins.
    step_cost: float = 0.0
    task_overrides: tuple[tuple[str, object], ...] = ()
    # ExecutorConfig fields (name, value) applied after the task's own executor_overrides, so that a caller can
    # change a setting a task fixes (e.g. ("approach_clearance_m", 0.0) for the straight approach on box-flip-push).
    executor_overrides: tuple[tuple[str, object], ...] = ()
    # Where the goal flow's pose comes from: "ground_truth" (the simulator), or from the camera alone,
    # "registration[:<ptreg method>]" (every frame on its own, as the paper) or "tracking[:<ptreg method>]" (from the
    # task's relative goal at the start, then registration near the last estimate and the goal; perception.py)
    pose_source: str = "ground_truth"
    # A first phase for flip tasks, run by reset() before the caller acts: the flip, by another policy than the
    # caller's push. "planning-flip": the planning baseline; "policy-flip": the trained policy `start_checkpoint`
    # (behind the reachability filter). It acts with the task's own executor (no executor_overrides) while the
    # residual tilt (flow.residual_tilt_deg) exceeds start_tilt_deg, for at most START_PHASE_STEPS steps, which
    # count toward the step budget. A drawn episode in which the goal face does not come up is redrawn, up to
    # start_redraws times (a start-state curriculum for training the push after a flip); an episode passed to
    # reset() in `options` is never redrawn: info["start_phase_ok"] says whether its flip came up.
    start_phase: str = ""
    start_checkpoint: str = ""
    start_tilt_deg: float = 30.0
    start_redraws: int = 8
    # Whether each step's info carries "relabel": the simulator's object and base poses at the observation acted on
    # and at the new one, the goal, the object's model points and the step's penalty, from which
    # legmanip.relabel recomputes the step under another goal (hindsight relabelling in training).
    relabel_info: bool = False
    # How a walk closer (walk_closer) heads: "goal", along the object's way to its goal, so that the goal lies ahead
    # of the object as at the start (session 42, against "keep" on seeds no earlier session chose anything on:
    # box-flip-push 87 -> 99 of 120, multi-push-random 97 -> 98 of 120, no episode lost); "keep", the robot's heading
    # (every walk before legmanip 0.1.42).
    walk_heading: str = "goal"

    def __post_init__(self):
        if self.walk_heading not in WALK_HEADINGS:
            raise ValueError(f"unknown walk_heading {self.walk_heading!r}; expected one of {WALK_HEADINGS}")
        if not (np.isfinite(self.step_cost) and self.step_cost >= 0.0):
            raise ValueError(f"step_cost must be a finite reward >= 0, got {self.step_cost}")
        if self.start_phase not in START_PHASES:
            raise ValueError(f"unknown start_phase {self.start_phase!r}; expected one of {START_PHASES}")
        if not (np.isfinite(self.start_tilt_deg) and 0.0 < self.start_tilt_deg < 90.0):
            raise ValueError(f"start_tilt_deg must be in (0, 90), got {self.start_tilt_deg}")
        if self.start_redraws < 0:
            raise ValueError(f"start_redraws must be >= 0, got {self.start_redraws}")
        if (self.start_phase == "policy-flip") != bool(self.start_checkpoint):
            raise ValueError("start_phase 'policy-flip' needs a start_checkpoint, and only it takes one; got "
                             f"start_phase={self.start_phase!r}, start_checkpoint={self.start_checkpoint!r}")

    def task_config(self) -> TaskConfig:
        """Returns the task configuration with this env's overrides applied."""
        return task_config(self.task, **dict(self.task_overrides))

    def executor_config(self) -> ExecutorConfig:
        """Returns the executor configuration the env runs: `executor`, then the task's overrides, then this
        env's `executor_overrides`."""
        return executor_config_for(self.executor, self.task_config(), self.executor_overrides)


def step_reward(flow_m: float, penalty: float, success: bool, step_cost: float) -> float:
    """Returns a step's reward: minus the mean flow after it (m) and its penalty, and minus `step_cost` unless it
    reached the goal (EnvConfig.step_cost). The env, the relabeller and the rollout's refused actions share it."""
    return -flow_m - penalty - (0.0 if success else step_cost)


def executor_config_for(config: ExecutorConfig, task: TaskConfig,
                        overrides: tuple[tuple[str, object], ...] = ()) -> ExecutorConfig:
    """Returns `config` with the task's executor overrides applied, then `overrides` (the caller's, which win)."""
    for source, settings in ((f"task {task.name!r}", task.executor_overrides), ("executor_overrides", overrides)):
        check_executor_settings(settings, source)
        config = dataclasses.replace(config, **dict(settings))
    return config


def check_executor_settings(settings: tuple[tuple[str, object], ...], source: str) -> None:
    """Raises ValueError, naming `source`, for an unknown ExecutorConfig field or a value that is not a finite
    number (every ExecutorConfig field is one)."""
    known = {f.name for f in dataclasses.fields(ExecutorConfig)}
    unknown = sorted(set(dict(settings)) - known)
    if unknown:
        raise ValueError(f"{source} overrides unknown executor settings {unknown}; known: {sorted(known)}")
    bad = sorted(name for name, value in settings if not (isinstance(value, (int, float))
                                                         and not isinstance(value, bool) and np.isfinite(value)))
    if bad:
        raise ValueError(f"{source} sets executor settings {bad} to values that are not finite numbers")


def parse_executor_overrides(items: list[str] | None) -> tuple[tuple[str, object], ...]:
    """Returns ((name, value), ...) from command-line items 'NAME=VALUE', each value converted to the type of
    that ExecutorConfig field; ValueError naming the item for an unknown field or a bad value."""
    types = {f.name: type(getattr(ExecutorConfig(), f.name)) for f in dataclasses.fields(ExecutorConfig)}
    parsed = []
    for item in items or ():
        name, sep, text = item.partition("=")
        if not sep or name not in types:
            raise ValueError(f"executor override {item!r} must be NAME=VALUE with NAME one of {sorted(types)}")
        try:
            value = types[name](text)
        except ValueError as error:
            raise ValueError(f"executor override {item!r}: {error}") from None
        check_executor_settings(((name, value),), f"executor override {item!r}")
        parsed.append((name, value))
    return tuple(parsed)


class LegManipEnv(gym.Env):
    """One Go1 in front of one object; each step is one push or flip primitive with a front leg."""

    metadata = {"render_modes": ["rgb_array"]}

    def __init__(self, config: EnvConfig | None = None, *, pose_source=None, render_mode: str | None = None,
                 **overrides):
        self.config = dataclasses.replace(config or EnvConfig(), **overrides)
        self.task = self.config.task_config()
        self.pose_source = pose_source or make_pose_source(self.config.pose_source)
        self.render_mode = render_mode
        n_object, n_background = self.config.perception.n_object, self.config.perception.n_background
        self.observation_space = pc_spaces.observation_space(n_object, n_background)
        self.action_space = pc_spaces.action_space(self.config.legs, n_object)
        self.executor_config = self.config.executor_config()
        self.executor = make_executor(self.config.fidelity, self.executor_config)
        self._start_executor = None
        if self.config.start_phase:
            if not self.task.flip:
                raise ValueError(f"start_phase {self.config.start_phase!r} needs a flip task, not {self.task.name!r}")
            self._start_executor = make_executor(self.config.fidelity,
                                                 executor_config_for(self.config.executor, self.task))
            if self.config.start_phase == "planning-flip":
                self._start_policy = pcpolicy.PlanningPolicy(legs=self.config.legs,
                                                             motion_scale=self._start_executor.config.motion_scale_m)
            else:
                from legmanip.reach_filter import ReachabilityFilter

                flip_policy = pcpolicy.Policy.from_checkpoint(self.config.start_checkpoint)
                if tuple(flip_policy.legs) != tuple(self.config.legs):
                    raise ValueError(f"start_checkpoint {self.config.start_checkpoint} acts with legs "
                                     f"{tuple(flip_policy.legs)}, this env with {tuple(self.config.legs)}")
                self._start_policy = ReachabilityFilter(flip_policy, _ReachOf(self, self._start_executor))
        self._start_phase_ok: bool | None = None
        self._start_counts = {"start_unreachable": 0, "start_falls": 0}
        self._rng = np.random.default_rng()
        self._episode_seed = 0
        self.scene: EpisodeScene | None = None
        self._observation: pcpolicy.Observation | None = None
        # (T_world_base, T_world_object) at the last observation, kept only with relabel_info
        self._observed_poses: tuple[np.ndarray, np.ndarray] | None = None
        self._relative_goal_base: np.ndarray | None = None  # the pose source's T_goal_current at the last observation
        self._steps = 0
        self._walks = 0
        self.frames: list[np.ndarray] = []  # RGB frames of the last primitive or walk (render_mode='rgb_array')

    # ----------------------------------------------------------------- accessors
    @property
    def sim(self):
        """Returns the legsim Simulator of the current episode."""
        self._require_episode()
        return self.scene.sim

    @property
    def episode(self):
        """Returns the current drawn Episode."""
        self._require_episode()
        return self.scene.episode

    @property
    def observation(self) -> pcpolicy.Observation:
        """Returns the last observation as a pcpolicy.Observation."""
        self._require_episode()
        return self._observation

    def reachable_actions(self, leg: str, point_indices: np.ndarray, motions: np.ndarray,
                          executor=None) -> np.ndarray:
        """Returns (K,) bool: whether touching object points `point_indices` (K,) of the last observation with
        `leg` and pushing by `motions` (K, 3) in [-1, 1] would pass the controller's reachability test, as
        `executor` runs it (default: this env's; the start phase asks its own)."""
        self._require_episode()
        if leg not in self.config.legs:
            raise ValueError(f"leg {leg!r} is not one of this env's legs {self.config.legs}")
        executor = self.executor if executor is None else executor
        indices = np.asarray(point_indices, dtype=np.int64)
        contacts = self._observation.object_points[indices].astype(np.float64)
        pushes = np.asarray(motions, dtype=np.float64) * executor.config.motion_scale_m
        return executor.reachable(self.scene, leg, contacts, pushes)

    def robot_state(self):
        """Returns the robot's state now as legctl reads it (legctl.RobotState: world frame, m, rad)."""
        self._require_episode()
        return to_controller_state(self.scene.sim.state())

    def mean_flow(self) -> float:
        """Returns the object's current mean flow to its goal (m), from the simulator's ground truth."""
        self._require_episode()
        scene = self.scene
        return mean_flow(scene.model_points, scene.sim.object_pose(scene.object_name), scene.goal_pose)

    def object_pose_estimate(self) -> np.ndarray:
        """Returns the object's world pose (4x4, m) as the pose source estimated it at the last observation (the
        simulator's pose with the ground-truth source)."""
        self._require_episode()
        base = self.scene.base_pose()
        relative_world = base @ self._relative_goal_base @ invert(base)  # T_goal_current, world
        return invert(relative_world) @ self.scene.goal_pose

    def walk_closer(self) -> dict:
        """Walks the robot (legctl's Walking state; full fidelity) to the pose that puts the object, where the pose
        source last saw it, at the task's nominal place ahead of a front foot that may push, and observes again
        (paper: "If the object is out of reach, the controller moves the robot closer"). EnvConfig.walk_heading
        "goal": the robot ends heading along the object's way to its goal, going round the object first where the
        turn is large (legmanip.walk_plan.goal_facing_walk); "keep": heading kept. Not a step: the step count and
        the goal stay. Returns legmanip.executor.walk_to's record of the last leg of the walk with `lost_sight`
        (the object left the camera's view: the observation is then the last one, and nothing more can be done
        this episode), `object_base_before` (m), `heading` (WalkPlan.heading) and `waypoints` (how many walk_to
        legs); `frames` then holds the walk's (render_mode 'rgb_array'). ValueError at proxy fidelity (the held
        trunk cannot walk)."""
        self._require_episode()
        if self.config.fidelity != "full":
            raise ValueError(f"walk_closer needs the full-fidelity robot; this env is {self.config.fidelity!r}")
        base, estimate = self.scene.base_pose(), self.object_pose_estimate()
        local = (invert(base) @ estimate)[:2, 3]
        places = self._object_places()
        object_xy, base_xy, base_yaw = estimate[:2, 3], base[:2, 3], yaw_of(base[:3, :3])
        if self.config.walk_heading == "goal":
            plan = goal_facing_walk(object_xy, self.scene.goal_pose[:2, 3], base_xy, base_yaw, places)
        else:
            plan = WalkPlan((kept_heading_stand(object_xy, base_xy, base_yaw, places),), "kept")

        # Walk each leg of the plan; QP stand settles only after the last
        self.frames = []
        for i, target in enumerate(plan.waypoints):
            last = i == len(plan.waypoints) - 1
            walk = walk_to(self.scene, target, WALK_SETTLE_S if last else 0.0,
                           frames=self.frames if self.render_mode else None)
            if walk["fell"]:
                break
        self._walks += 1
        walk |= {"object_base_before": np.round(local, 4).tolist(), "lost_sight": False, "heading": plan.heading,
                 "waypoints": len(plan.waypoints)}
        if not walk["fell"]:
            try:
                self._observation = self._observe()
            except PerceptionError:
                walk["lost_sight"] = True
        return walk

    def object_off_place_m(self) -> float:
        """Returns how far (m, horizontal) the object, where the pose source last saw it, lies from the nearest of
        the task's nominal places ahead of a front foot that may push (base frame): where a walk closer puts it."""
        self._require_episode()
        local = (invert(self.scene.base_pose()) @ self.object_pose_estimate())[:2, 3]
        return float(min(np.hypot(local[0] - x, local[1] - y) for x, y in self._object_places()))

    def _object_places(self) -> list[tuple[float, float]]:
        """Returns the object's nominal places (x, y; base frame, m), one per leg that may push: the task's, ahead of
        FL (y > 0), and its mirror ahead of FR."""
        nominal = tuple(float(v) for v in self.task.object_xy)
        return [p for leg, p in (("FL", nominal), ("FR", (nominal[0], -nominal[1]))) if leg in self.config.legs]

    def unreachable_step_reward(self) -> float:
        """Returns the reward a step at an unreachable contact would get now: it moves nothing, so minus the current
        mean flow, the unreachable penalty and the step cost (the episode cannot be won, or it would have ended)."""
        return step_reward(self.mean_flow(), self.config.unreachable_penalty, False, self.config.step_cost)

    # ----------------------------------------------------------------- gym API
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Draws an episode (seeded), builds its scene, readies the robot and returns the first observation."""
        super().reset(seed=seed)
        if seed is not None:
            self._rng = np.random.default_rng(seed)
            self._episode_seed = int(seed)
        given = (options or {}).get("episode")
        for _ in range(1 + (self.config.start_redraws if given is None else 0)):
            episode = given if given is not None else self._draw_episode()
            if self.scene is not None:
                self.scene.close()
            self.scene = build_episode_scene(episode, self.task, self.config.sim, self.executor,
                                             seed=int(self._rng.integers(2**31)))
            self._steps = 0
            self._walks = 0
            self.frames = []
            self.pose_source.start_episode(self.scene)
            self._observation = self._observe()
            if not self.config.start_phase:
                break
            self._start_phase_ok = self._run_start_phase()
            if self._start_phase_ok:
                break
        return self._observation.to_dict(), self._info(None)

    def step(self, action):
        """Executes one primitive and returns (observation, reward, terminated, truncated, info)."""
        self._require_episode()
        decoded = pc_spaces.decode_action(action, self.config.legs, self.config.perception.n_object)
        contact = decoded.contact_point(self._observation)
        motion = np.asarray(decoded.motion, dtype=np.float64)

        # Execute the primitive, then let the object come to rest
        self.frames = []
        poses_before = self._observed_poses
        self.pose_source.expect_push(self.scene, self._observation.object_points, contact,
                                     motion * self.executor_config.motion_scale_m)
        result = self.executor.execute(self.scene, decoded.leg, contact.astype(np.float64), motion,
                                       frames=self.frames if self.render_mode else None)
        self._steps += 1

        flow = self.mean_flow()
        penalty = (self.config.unreachable_penalty if result.unreachable else 0.0) + (
            self.config.fall_penalty if result.fell else 0.0)
        success = flow < self.task.success_mean_flow_m
        reward = step_reward(flow, penalty, success, self.config.step_cost)
        try:
            self._observation = self._observe()
            lost_sight = False
        except PerceptionError:
            lost_sight = True  # the object left the camera's view: nothing more can be done this episode
        terminated = bool(success or result.fell or lost_sight)
        truncated = bool(not terminated and self._steps >= self.task.max_steps)
        info = self._info(result) | {"lost_sight": lost_sight}
        if self.config.relabel_info:
            info["relabel"] = self._relabel_record(poses_before, penalty, ends=bool(result.fell or lost_sight))
        return self._observation.to_dict(), float(reward), terminated, truncated, info

    def render(self):
        """Returns an RGB picture (H, W, 3) uint8 of the scene from the overview camera."""
        self._require_episode()
        return self.scene.sim.render(640, 480)

    def snapshot(self) -> LegManipEnv:
        """Returns an independent copy of this env as it is now, mid-episode too: simulator, controller, executor,
        episode and counters, so that stepping the copy with an action gives what stepping this env would, and
        leaves this env as it was (a look-ahead, or counterfactual outcomes of one state). MuJoCo only: a PyBullet
        simulator cannot be copied and raises TypeError. The copy owns its simulator; close it when done."""
        return copy.deepcopy(self)

    def close(self):
        """Releases the simulator."""
        if self.scene is not None:
            self.scene.close()
            self.scene = None

    # ----------------------------------------------------------------- internals
    def _draw_episode(self):
        episode_rng = np.random.default_rng([self._episode_seed, int(self._rng.integers(2**31))])
        return sample_episode(self.task, episode_rng, seed=self._episode_seed, object_names=self._object_names())

    def _run_start_phase(self) -> bool:
        """Lets the start policy flip with the task's executor; returns whether the goal face came up."""
        self._start_counts = {"start_unreachable": 0, "start_falls": 0}
        for _ in range(START_PHASE_STEPS + 1):
            observation = self._observation
            if residual_tilt_deg(observation.object_points, observation.goal_flow) <= self.config.start_tilt_deg:
                return True
            if self._steps == START_PHASE_STEPS:
                return False
            action = self._start_policy.act(observation)
            contact = observation.object_points[action.point_index].astype(np.float64)
            self.pose_source.expect_push(self.scene, observation.object_points, contact,
                                         np.asarray(action.motion) * self._start_executor.config.motion_scale_m)
            result = self._start_executor.execute(self.scene, action.leg, contact,
                                                  np.asarray(action.motion, dtype=np.float64))
            self._steps += 1
            self._start_counts["start_unreachable"] += int(result.unreachable)
            self._start_counts["start_falls"] += int(result.fell)
            if result.fell:
                return False
            try:
                self._observation = self._observe()
            except PerceptionError:
                return False
        return False

    def _object_names(self) -> tuple[str, ...]:
        if self.task.object_kind != "multi":
            return ()
        from legmanip.scene import object_set_names

        return object_set_names(self.task)

    def _observe(self) -> pcpolicy.Observation:
        scene = self.scene
        noise = legsim.DepthNoise(depth_std_m=0.002, dropout=0.01) if self.config.camera_noise else None
        frame = scene.sim.capture("head", noise=noise)
        perceived = split_clouds(frame, scene.object_name, self.config.perception,
                                 seed=int(self._rng.integers(2**31)))
        relative = self.pose_source.relative_goal_base(scene, perceived.raw_object_points)
        flow = observation_flow(perceived.object_points, relative)
        self._relative_goal_base = relative
        if self.config.relabel_info:
            self._observed_poses = (scene.base_pose().copy(), scene.object_pose().copy())
        return pcpolicy.Observation(object_points=perceived.object_points,
                                    background_points=perceived.background_points, goal_flow=flow)

    def _relabel_record(self, poses_before: tuple[np.ndarray, np.ndarray], penalty: float, ends: bool) -> dict:
        """Returns what legmanip.relabel needs to recompute this step under another goal (world frame, m)."""
        base_before, object_before = poses_before
        scene = self.scene
        # the poses now, at the new observation (after a lost sight the observation is the last one, but the step
        # ends the episode, so that only its reward, from the pose now, counts)
        return {"base_pose_before": base_before, "object_pose_before": object_before,
                "base_pose": scene.base_pose().copy(), "object_pose": scene.object_pose().copy(),
                "goal_pose": scene.goal_pose.copy(),
                "model_points": scene.model_points.copy(), "penalty": float(penalty), "ends_episode": ends,
                "success_mean_flow_m": self.task.success_mean_flow_m, "step_cost": self.config.step_cost}

    def _info(self, result: PrimitiveResult | None) -> dict:
        flow = self.mean_flow()
        info = {
            "mean_flow_m": flow,
            "is_success": flow < self.task.success_mean_flow_m,
            "steps": self._steps,
            "walks": self._walks,
            "unreachable": bool(result.unreachable) if result else False,
            "fell": bool(result.fell) if result else False,
        }
        if self.config.start_phase:
            # what the start phase did in this episode (its steps are in "steps")
            info |= {"start_phase_ok": bool(self._start_phase_ok)} | self._start_counts
        if result is not None:
            info["primitive"] = result.summary()
        return info

    def _require_episode(self) -> None:
        if self.scene is None:
            raise RuntimeError("call reset() before using the environment")


class _ReachOf:
    """The env's reachability test as another executor (the start phase's) answers it, for a ReachabilityFilter."""

    def __init__(self, env, executor):
        self.env, self.executor = env, executor

    def reachable_actions(self, leg: str, point_indices: np.ndarray, motions: np.ndarray) -> np.ndarray:
        """Returns (K,) bool, as LegManipEnv.reachable_actions with this executor."""
        return self.env.reachable_actions(leg, point_indices, motions, executor=self.executor)


ENV_IDS = {
    "box-push-fixed": "legmanip/BoxPushFixed-v0",
    "box-push-random": "legmanip/BoxPushRandom-v0",
    "box-flip-push": "legmanip/BoxFlipPush-v0",
    "multi-push-fixed": "legmanip/MultiPushFixed-v0",
    "multi-push-random": "legmanip/MultiPushRandom-v0",
}


def register_envs() -> None:
    """Registers the five tasks with gymnasium (idempotent)."""
    for task, env_id in ENV_IDS.items():
        if env_id not in gym.registry:
            gym.register(id=env_id, entry_point="legmanip.env:LegManipEnv", kwargs={"task": task})

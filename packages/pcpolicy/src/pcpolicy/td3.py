"""HybridTD3: HACMan-style hybrid discrete-continuous TD3 on Stable-Baselines3, with leg selection.

The discrete part of the action (which object point, which leg) is chosen by a location policy over the
critic map; the continuous part (motion) is the actor map at that point. Differences from SB3's TD3, all in
overridden extension points:

* ``_sample_action``: location = softmax(Q1/β) over object points and legs, ε-uniform, batched over all envs;
  uniform location and motion before ``learning_starts``; Gaussian noise on the motion after warm-up.
* ``behaviour_prior`` (optional, not saved): a fraction ``prior_fraction`` of rollout steps, warm-up included,
  act with another policy (e.g. the scripted planner) plus the motion noise; off-policy TD3 learns from them.
* ``prior_bc_weight`` (optional, not saved): adds behaviour cloning toward the prior's motions, on the prior's
  transitions (the replay buffer marks them), to the actor loss; ``prior_margin_weight`` adds DQfD's large-margin
  loss over locations to the critic loss, so that the critic ranks the prior's contacts first.
* ``_store_transition``: stores the PointNet++ sampling indices of both observations with the transition
  (each observation's indices are computed exactly once), and the real terminal observation of each episode.
* ``goal_relabeller`` (optional, not saved): when an episode ends, it returns the episode's transitions again
  under other goals (hindsight experience replay: new goal flows, rewards and ends, the same points and
  actions); they are stored beside the real ones, ``n_envs`` at a time.
* ``store_refused_actions`` (optional, not saved): an action filter that replaces exploring actions the robot
  cannot execute reports them (``last_refused``, a list of ``RefusedAction``); each is stored as the transition
  it would have been: from its observation back to the same one (a wasted step), with the reward the filter
  gives. Without them the critic never sees a refused pair and nothing stops its values there from drifting up.
* ``train``: critic target = r + γ(1 - done) Σ softmax(min(Q1', Q2')/β) · min(Q1', Q2') over points and legs
  at the target actor's noisy per-point motions, clamped to ``q_clamp``; critic loss at the stored point, leg
  and motion; actor loss -Σ softmax(Q1/β) · Q1 over object points and legs (weights not differentiated);
  critic / actor / target updates at configurable rates per env step (paper: 2 / 0.5 / 0.5).

The paper's learned baselines train through the same class: ``location_policy="random"`` (uniform location
everywhere) and ``motion_policy="flow"`` (motion = goal flow / ``flow_motion_scale``, no actor).
"""

from __future__ import annotations

import dataclasses
import pathlib
import sys
from collections.abc import Callable
from typing import Any, ClassVar, NamedTuple

import numpy as np
import torch
from gymnasium import spaces
from stable_baselines3.common.buffers import DictReplayBuffer
from stable_baselines3.common.logger import HumanOutputFormat, Logger
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.type_aliases import Schedule
from stable_baselines3.common.utils import polyak_update
from stable_baselines3.td3 import TD3
from torch.nn import functional as F

from .config import HybridTD3Config, NetworkConfig, cpu_network_config
from .maps import (
    ActorMap,
    CriticMap,
    LocationChoice,
    MapConstraint,
    apply_map_constraint,
    choose_locations,
    flow_motion_map,
    leg_subset_state,
    location_expectation,
    mask_scores,
    observation_indices,
    observation_to_tensors,
    prepare_inputs,
)
from .pointnet2 import sampling_index_shapes
from .spaces import (
    BACKGROUND_POINTS,
    LEG_INDEX_SLOT,
    MOTION_SLOTS,
    OBJECT_POINTS,
    POINT_INDEX_SLOT,
    Observation,
    action_space,
    encode_action,
    observation_space,
    validate_observation_batch,
)

IndexArrays = dict[str, np.ndarray]


class EpisodeTransition(NamedTuple):
    """One real transition of an ended episode, as a goal relabeller is given it (one env's arrays)."""

    #: observation and next observation: OBJECT_POINTS / BACKGROUND_POINTS / "goal_flow", (N, 3) float32 each
    observation: dict[str, np.ndarray]
    next_observation: dict[str, np.ndarray]
    #: (5,) action vector [point, leg, motion x3]
    action: np.ndarray
    reward: float
    #: whether the episode ended here for good (no bootstrap), or was cut off by its time limit
    terminated: bool
    truncated: bool
    #: the env's info dict of this step
    info: dict[str, Any]


class RelabelledTransition(NamedTuple):
    """One transition of an episode under another goal: what a goal relabeller returns.

    Only what depends on the goal changes; points and action are the episode's transition ``step``'s.
    """

    #: index of the transition in its episode
    step: int
    #: (N_object, 3) goal flow of the observation and of the next observation under the new goal
    goal_flow: np.ndarray
    next_goal_flow: np.ndarray
    reward: float
    #: whether the new goal ends the episode here for good (reached, or a fall), or the time limit cuts it off
    terminated: bool
    truncated: bool


class RefusedAction(NamedTuple):
    """An exploring action the robot cannot execute, as an action filter reports it when it replaces the action.

    Executed, it would change nothing but the step count: the env would give ``reward`` and the same observation.
    """

    #: which env of the vector the action was refused in
    env_index: int
    #: (5,) action vector [point, leg, motion x3]
    action: np.ndarray
    reward: float


#: A goal relabeller: an ended episode's transitions in order -> transitions of that episode under other goals.
GoalRelabeller = Callable[[list[EpisodeTransition]], list[RelabelledTransition]]


def critic_target_values(
    rewards: torch.Tensor,
    dones: torch.Tensor,
    next_q1: torch.Tensor,
    next_q2: torch.Tensor,
    *,
    beta: float,
    gamma: float,
    q_clamp: tuple[float, float],
    uniform_location: bool = False,
    allowed: torch.Tensor | None = None,
) -> torch.Tensor:
    """TD target (B,): r + γ(1-done) E_{softmax(min Q'/β)}[min Q'] over points and legs, clamped.

    rewards, dones (B,); next_q1, next_q2 (B, N_o, L) target-critic maps at the target actor's motions.
    ``uniform_location``: expectation under the uniform location policy (random-location baseline).
    ``allowed``: (B, N_o, L) bool, the pairs a map constraint lets the policy choose; the expectation runs over
    those alone.
    """
    next_value = location_expectation(torch.minimum(next_q1, next_q2), beta, allowed=allowed,
                                      uniform=uniform_location)
    target = rewards + (1.0 - dones) * gamma * next_value
    return target.clamp(q_clamp[0], q_clamp[1])


# --- replay buffer -----------------------------------------------------------------------------------------


class HybridReplayBufferSamples(NamedTuple):
    """A batch: observations and their sampling indices, actions [point, leg, motion], rewards, dones."""

    observations: dict[str, torch.Tensor]
    actions: torch.Tensor
    next_observations: dict[str, torch.Tensor]
    dones: torch.Tensor
    rewards: torch.Tensor
    indices: dict[str, torch.Tensor]
    next_indices: dict[str, torch.Tensor]
    discounts: torch.Tensor | None = None
    #: (B,) 1.0 where the behaviour prior chose the action, else 0.0 (None: no prior transitions to tell).
    from_prior: torch.Tensor | None = None


class HybridReplayBuffer(DictReplayBuffer):
    """DictReplayBuffer that also keeps the PointNet++ sampling indices of both observations.

    ``index_shapes`` is :func:`pcpolicy.pointnet2.sampling_index_shapes` for the network; indices are stored
    as int16 (int32 for clouds over 32767 points), interpolation weights as float32.
    """

    def __init__(
        self,
        buffer_size: int,
        observation_space: spaces.Dict,
        action_space: spaces.Space,
        device: torch.device | str = "auto",
        n_envs: int = 1,
        optimize_memory_usage: bool = False,
        handle_timeout_termination: bool = True,
        index_shapes: dict[str, tuple[tuple[int, ...], str]] | None = None,
    ):
        super().__init__(
            buffer_size,
            observation_space,
            action_space,
            device=device,
            n_envs=n_envs,
            optimize_memory_usage=optimize_memory_usage,
            handle_timeout_termination=handle_timeout_termination,
        )
        if not index_shapes:
            raise ValueError("HybridReplayBuffer needs index_shapes (see pointnet2.sampling_index_shapes)")
        n_points = observation_space[OBJECT_POINTS].shape[0] + observation_space[BACKGROUND_POINTS].shape[0]
        index_dtype = np.int16 if n_points <= np.iinfo(np.int16).max else np.int32
        self.index_shapes = dict(index_shapes)

        def allocate() -> IndexArrays:
            return {
                name: np.zeros(
                    (self.buffer_size, self.n_envs, *shape),
                    dtype=index_dtype if kind == "index" else np.float32,
                )
                for name, (shape, kind) in self.index_shapes.items()
            }

        self.indices = allocate()
        self.next_indices = allocate()
        self.from_prior = np.zeros((self.buffer_size, self.n_envs), dtype=bool)

    def add(  # type: ignore[override]
        self,
        obs: dict[str, np.ndarray],
        next_obs: dict[str, np.ndarray],
        action: np.ndarray,
        reward: np.ndarray,
        done: np.ndarray,
        infos: list[dict[str, Any]],
        obs_indices: IndexArrays | None = None,
        next_obs_indices: IndexArrays | None = None,
        from_prior: np.ndarray | None = None,
    ) -> None:
        """Add one vector step (n_envs transitions) with the sampling indices of obs and next_obs, and which of
        its actions (n_envs,) bool the behaviour prior chose (default none)."""
        if obs_indices is None or next_obs_indices is None:
            raise ValueError("HybridReplayBuffer.add needs obs_indices and next_obs_indices")
        for name in self.index_shapes:
            self.indices[name][self.pos] = obs_indices[name]
            self.next_indices[name][self.pos] = next_obs_indices[name]
        self.from_prior[self.pos] = False if from_prior is None else np.asarray(from_prior, dtype=bool)
        super().add(obs, next_obs, action, reward, done, infos)

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        if "from_prior" not in state:  # a buffer saved before pcpolicy 0.1.5: its transitions are unmarked
            self.from_prior = np.zeros((self.buffer_size, self.n_envs), dtype=bool)

    def _get_samples(self, batch_inds: np.ndarray, env: Any = None) -> HybridReplayBufferSamples:  # type: ignore[override]
        if env is not None:
            raise ValueError("HybridReplayBuffer does not support VecNormalize")
        env_indices = np.random.randint(0, high=self.n_envs, size=(len(batch_inds),))

        def take(arrays: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
            return {key: value[batch_inds, env_indices] for key, value in arrays.items()}

        def index_tensors(arrays: dict[str, np.ndarray]) -> dict[str, torch.Tensor]:
            out = {}
            for name, value in take(arrays).items():
                tensor = torch.as_tensor(value, device=self.device)
                out[name] = tensor.long() if self.index_shapes[name][1] == "index" else tensor
            return out

        dones = self.dones[batch_inds, env_indices] * (1 - self.timeouts[batch_inds, env_indices])
        return HybridReplayBufferSamples(
            observations={k: self.to_torch(v) for k, v in take(self.observations).items()},
            actions=self.to_torch(self.actions[batch_inds, env_indices]),
            next_observations={k: self.to_torch(v) for k, v in take(self.next_observations).items()},
            dones=self.to_torch(dones),
            rewards=self.to_torch(self.rewards[batch_inds, env_indices]),
            indices=index_tensors(self.indices),
            next_indices=index_tensors(self.next_indices),
            from_prior=self.to_torch(self.from_prior[batch_inds, env_indices].astype(np.float32)),
        )


# --- SB3 policy ---------------------------------------------------------------------------------------------


class PointCloudTD3Policy(BasePolicy):
    """SB3 policy holding the actor map, the twin critic maps and their targets (as TD3Policy does)."""

    actor: ActorMap
    actor_target: ActorMap
    critic: CriticMap
    critic_target: CriticMap

    def __init__(
        self,
        observation_space: spaces.Dict,
        action_space: spaces.Box,
        lr_schedule: Schedule,
        network: NetworkConfig | None = None,
        n_critics: int = 2,
        optimizer_class: type[torch.optim.Optimizer] = torch.optim.Adam,
        optimizer_kwargs: dict[str, Any] | None = None,
    ):
        super().__init__(
            observation_space,
            action_space,
            optimizer_class=optimizer_class,
            optimizer_kwargs=optimizer_kwargs,
            squash_output=False,
        )
        self.network = network or cpu_network_config()
        self.n_critics = n_critics
        self.n_legs = int(round(float(action_space.high[LEG_INDEX_SLOT]))) + 1
        self._build(lr_schedule)

    def _build(self, lr_schedule: Schedule) -> None:
        self.actor = ActorMap(self.network, self.n_legs)
        self.actor_target = ActorMap(self.network, self.n_legs)
        self.actor_target.load_state_dict(self.actor.state_dict())
        self.critic = CriticMap(self.network, self.n_legs, self.n_critics)
        self.critic_target = CriticMap(self.network, self.n_legs, self.n_critics)
        self.critic_target.load_state_dict(self.critic.state_dict())
        self.actor.optimizer = self.optimizer_class(
            self.actor.parameters(), lr=lr_schedule(1), **self.optimizer_kwargs
        )
        self.critic.optimizer = self.optimizer_class(
            self.critic.parameters(), lr=lr_schedule(1), **self.optimizer_kwargs
        )
        self.actor_target.train(False)
        self.critic_target.train(False)

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        data.update(
            network=self.network,
            n_critics=self.n_critics,
            lr_schedule=self._dummy_schedule,
            optimizer_class=self.optimizer_class,
            optimizer_kwargs=self.optimizer_kwargs,
        )
        return data

    @torch.no_grad()
    def maps(
        self, observation: dict[str, torch.Tensor], indices: dict[str, torch.Tensor]
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """Critic map Q1 (B, N_o, L) at the actor map, and the actor map (B, N_o, L, 3)."""
        motion = self.actor(observation, indices)
        q1 = self.critic.q_maps(self.critic.point_features(observation, indices), motion, n_heads=1)[0]
        return q1, motion

    def _predict(self, observation: Any, deterministic: bool = False) -> torch.Tensor:
        """Greedy action vectors (B, 5) for SB3's BasePolicy.predict."""
        indices = observation_indices(observation, self.network)
        q1, motion = self.maps(observation, indices)
        choice = choose_locations(q1, motion, beta=1.0, deterministic=True)
        return torch.as_tensor(encode_choice(choice), device=self.device)

    def set_training_mode(self, mode: bool) -> None:
        """Train/eval mode for the online networks (targets stay in eval mode)."""
        self.actor.train(mode)
        self.critic.train(mode)
        self.training = mode


def encode_choice(choice: LocationChoice) -> np.ndarray:
    """LocationChoice -> action vectors (B, 5) [point_index, leg_index, motion]."""
    batch = choice.point_index.shape[0]
    vectors = np.zeros((batch, 5), dtype=np.float32)
    vectors[:, POINT_INDEX_SLOT] = choice.point_index
    vectors[:, LEG_INDEX_SLOT] = choice.leg_index
    vectors[:, MOTION_SLOTS] = choice.motion
    return vectors


def _with_weighted_term(loss: torch.Tensor, term: torch.Tensor | None, weight: float, log: list[float]) -> torch.Tensor:
    """Returns loss + weight * term, recording term in `log`; loss unchanged when the term is off (None)."""
    if term is None:
        return loss
    log.append(float(term.item()))
    return loss + weight * term


# --- the algorithm ------------------------------------------------------------------------------------------


class HybridTD3(TD3):
    """TD3 with a point-and-leg location policy over critic maps (HACMan, with the paper's leg selection).

    The env must have ``pcpolicy.spaces.observation_space(config.n_object, config.n_background)`` and
    ``pcpolicy.spaces.action_space(config.legs, config.n_object)``; it decodes actions with
    ``pcpolicy.spaces.decode_action(vector, legs)``.
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {"PointCloudPolicy": PointCloudTD3Policy}
    policy: PointCloudTD3Policy
    replay_buffer: HybridReplayBuffer

    def __init__(
        self,
        policy: str | type[PointCloudTD3Policy] = "PointCloudPolicy",
        env: Any = None,
        config: HybridTD3Config | None = None,
        *,
        seed: int | None = None,
        verbose: int = 0,
        device: torch.device | str = "cpu",
        tensorboard_log: str | None = None,
        stats_window_size: int = 100,
        _init_setup_model: bool = True,
    ):
        config = config or HybridTD3Config()
        index_shapes = sampling_index_shapes(
            config.network.backbone, config.n_object + config.n_background, config.n_object
        )
        super().__init__(
            policy,
            env,
            learning_rate=config.learning_rate,
            buffer_size=config.buffer_size,
            learning_starts=config.learning_starts,
            batch_size=config.batch_size,
            tau=config.tau,
            gamma=config.gamma,
            train_freq=(1, "step"),
            gradient_steps=-1,  # train() receives the env steps of the rollout and applies the update rates
            action_noise=None,  # motion noise is applied in _sample_action, after the location choice
            replay_buffer_class=HybridReplayBuffer,
            replay_buffer_kwargs={"index_shapes": index_shapes},
            policy_kwargs={"network": config.network},
            policy_delay=1,
            target_policy_noise=config.target_policy_noise,
            target_noise_clip=config.target_noise_clip,
            stats_window_size=stats_window_size,
            tensorboard_log=tensorboard_log,
            verbose=verbose,
            seed=seed,
            device=device,
            _init_setup_model=False,
        )
        self.config = config
        self._rng = np.random.default_rng(seed)
        self._critic_credit = 0.0
        self._actor_credit = 0.0
        self._target_credit = 0.0
        self._n_actor_updates = 0
        self._n_target_updates = 0
        self._last_obs_indices: IndexArrays | None = None
        #: Optional hook ``(vectors (B, 5), choice: LocationChoice) -> vectors (B, 5)`` applied to the exploring
        #: rollout actions after the location choice (e.g. to replace pairs the robot cannot execute). Not saved.
        self.action_filter: Callable[[np.ndarray, LocationChoice], np.ndarray] | None = None
        #: Optional map constraint (pcpolicy.maps.MapConstraint): which (point, leg) pairs the policy may choose
        #: and the motions it executes there, applied in the rollout, the TD target and the actor loss, so that
        #: the critic learns the values of the constrained actions. Act with the same constraint
        #: (``to_policy()`` passes it on). Not saved: set it again after loading.
        self.map_constraint: MapConstraint | None = None
        #: Optional behaviour prior (any PointCloudPolicy over ``config.legs``): with probability ``prior_fraction``
        #: per env step, warm-up included, the rollout acts with it instead (its motion plus
        #: ``config.exploration_noise``). It seeds the replay buffer with what a scripted strategy achieves; the
        #: learner stays off-policy TD3. Not saved: set it again after loading. ``prior_actions`` counts its
        #: steps in this process.
        self.behaviour_prior: Any = None
        self.prior_fraction = 0.0
        self.prior_actions = 0
        #: Weight of a behaviour-cloning term in the actor loss: the mean squared distance, over the prior's
        #: transitions in the batch, between the actor's motion at the stored point and leg and the motion the
        #: prior executed (as DDPG from demonstrations adds to its actor). 0 (default) is plain TD3. Not saved.
        self.prior_bc_weight = 0.0
        #: Weight of a large-margin term in the critic loss (DQfD's supervised loss, over locations): on the
        #: prior's transitions, max over (point, leg) of [Q(s, point, leg) + ``prior_margin`` off the prior's
        #: location] - Q(s, prior's action), so the critic ranks the prior's contacts above its other locations
        #: by at least ``prior_margin``. 0 (default) is plain TD3. Not saved.
        self.prior_margin_weight = 0.0
        self.prior_margin = 0.1
        #: Optional hindsight relabeller (GoalRelabeller): each ended episode's transitions are stored again under
        #: the goals it returns. Not saved; the transitions of unfinished episodes, and fewer than n_envs relabelled
        #: ones waiting to be stored, are not in a checkpoint. ``relabelled_transitions`` counts those stored in
        #: this process.
        self.goal_relabeller: GoalRelabeller | None = None
        self.relabelled_transitions = 0
        self._episodes: dict[int, list[tuple[EpisodeTransition, IndexArrays, IndexArrays]]] = {}
        # (observation, next observation, action, reward, terminated, truncated, indices, next indices) each
        self._relabelled: list[tuple] = []
        #: Whether the exploring actions the action filter refused (its ``last_refused`` after each call, a list
        #: of RefusedAction) are stored as wasted steps: from their observation back to it, not done, with the
        #: filter's reward; n_envs at a time, never marked as the prior's. Not saved; fewer than n_envs waiting
        #: are not in a checkpoint. ``refused_transitions`` counts those stored in this process.
        self.store_refused_actions = False
        self.refused_transitions = 0
        self._refused: list[tuple] = []
        self._last_from_prior: np.ndarray | None = None
        self._bc_losses: list[float] = []
        self._margin_losses: list[float] = []
        if _init_setup_model:  # (SB3's load() passes False and checks the saved spaces itself)
            if env is not None:
                self._check_spaces()
            self._setup_model()

    # -- helpers --------------------------------------------------------------------------------------------

    def _check_spaces(self) -> None:
        cfg = self.config
        expected_obs = observation_space(cfg.n_object, cfg.n_background)
        expected_act = action_space(cfg.legs, cfg.n_object)
        if not isinstance(self.observation_space, spaces.Dict) or set(self.observation_space.spaces) != set(
            expected_obs.spaces
        ):
            raise ValueError(f"env observation space must be {expected_obs}, got {self.observation_space}")
        for key, space in expected_obs.spaces.items():
            if self.observation_space[key].shape != space.shape:
                raise ValueError(
                    f"env observation {key!r} has shape {self.observation_space[key].shape}, "
                    f"config expects {space.shape}"
                )
        if (
            not isinstance(self.action_space, spaces.Box)
            or self.action_space.shape != expected_act.shape
            or not np.array_equal(self.action_space.low, expected_act.low)
            or not np.array_equal(self.action_space.high, expected_act.high)
        ):
            raise ValueError(
                f"env action space must be pcpolicy.spaces.action_space({cfg.legs}, {cfg.n_object}) = {expected_act}, "
                f"got {self.action_space}"
            )

    @property
    def beta(self) -> float:
        """Location temperature β."""
        return self.config.location_temperature

    def compute_indices(self, observations: dict[str, np.ndarray]) -> IndexArrays:
        """Validated batched observation dict (B, N, 3) -> its sampling indices as numpy arrays."""
        validate_observation_batch(observations, self.config.n_object, self.config.n_background)
        tensors = observation_to_tensors(observations, self.device)
        return {k: v.cpu().numpy() for k, v in observation_indices(tensors, self.config.network).items()}

    def _indices_to_torch(self, indices: IndexArrays) -> dict[str, torch.Tensor]:
        out = {}
        for name, value in indices.items():
            tensor = torch.as_tensor(value, device=self.device)
            out[name] = tensor.long() if tensor.dtype != torch.float32 else tensor
        return out

    def choose(
        self, observations: dict[str, np.ndarray], indices: IndexArrays, *, deterministic: bool, explore: bool
    ) -> LocationChoice:
        """Location policy batched over observations; ``explore`` adds ε-uniform locations and motion noise."""
        cfg = self.config
        raw = observation_to_tensors(observations, self.device)
        tensors = prepare_inputs(raw, cfg.network.flow_scale)
        torch_indices = self._indices_to_torch(indices)
        with torch.no_grad():
            if cfg.motion_policy == "flow":
                motion = flow_motion_map(raw["goal_flow"], len(cfg.legs), cfg.flow_motion_scale)
            else:
                motion = self.actor(tensors, torch_indices)
            motion, allowed = apply_map_constraint(self.map_constraint, raw, motion)
            features = self.critic.point_features(tensors, torch_indices)
            q1 = mask_scores(self.critic.q_maps(features, motion, n_heads=1)[0], allowed)
        random_location = cfg.location_policy == "random"
        choice = choose_locations(
            q1,
            motion,
            allowed=allowed,
            beta=self.beta,
            deterministic=deterministic and not random_location,
            epsilon=1.0 if random_location else (cfg.epsilon if explore else 0.0),
            motion_noise=cfg.exploration_noise if explore and cfg.motion_policy == "learned" else 0.0,
            rng=self._rng,
        )
        if self.map_constraint is None or not explore:
            return choice
        # the exploration noise must not undo the constraint (e.g. add a vertical part to a level push)
        rows = np.arange(len(choice.point_index))
        noisy_map = motion.clone()
        noisy_map[rows, choice.point_index, choice.leg_index] = torch.as_tensor(choice.motion, device=motion.device)
        noisy = apply_map_constraint(self.map_constraint, raw, noisy_map)[0]
        return dataclasses.replace(
            choice, motion=noisy[rows, choice.point_index, choice.leg_index].cpu().numpy().astype(np.float32))

    # -- SB3 extension points -------------------------------------------------------------------------------

    def _setup_learn(
        self,
        total_timesteps: int,
        callback: Any = None,
        reset_num_timesteps: bool = True,
        tb_log_name: str = "run",
        progress_bar: bool = False,
    ) -> tuple[int, Any]:
        if not self._custom_logger and self.tensorboard_log is None:
            # SB3's default logger makes an empty /tmp/SB3-<date> folder on every learn(); log nowhere instead.
            outputs = [HumanOutputFormat(sys.stdout)] if self.verbose >= 1 else []
            self.set_logger(Logger(folder=None, output_formats=outputs))
        previous_obs = self._last_obs
        result = super()._setup_learn(
            total_timesteps, callback, reset_num_timesteps, tb_log_name, progress_bar
        )
        if self._last_obs is not previous_obs:
            # the env was reset: the cached indices and unfinished episodes belong to other observations
            self._last_obs_indices = None
            self._episodes = {}
        return result

    def _sample_action(
        self, learning_starts: int, action_noise: Any = None, n_envs: int = 1
    ) -> tuple[np.ndarray, np.ndarray]:
        assert self._last_obs is not None, "self._last_obs was not set"
        observations = self._last_obs
        if self._last_obs_indices is None:
            self._last_obs_indices = self.compute_indices(observations)  # type: ignore[arg-type]
        n_object, n_legs = self.config.n_object, len(self.config.legs)
        if self.num_timesteps < learning_starts:
            vectors = np.zeros((n_envs, 5), dtype=np.float32)
            vectors[:, POINT_INDEX_SLOT] = self._rng.integers(0, n_object, size=n_envs)
            vectors[:, LEG_INDEX_SLOT] = self._rng.integers(0, n_legs, size=n_envs)
            if self.config.motion_policy == "flow":  # the flow baseline's motion is never free
                flow = np.asarray(observations["goal_flow"])[np.arange(n_envs), vectors[:, 0].astype(int)]
                vectors[:, MOTION_SLOTS] = np.clip(flow / self.config.flow_motion_scale, -1.0, 1.0)
            else:
                vectors[:, MOTION_SLOTS] = self._rng.uniform(-1.0, 1.0, size=(n_envs, 3))
        else:
            choice = self.choose(observations, self._last_obs_indices, deterministic=False, explore=True)  # type: ignore[arg-type]
            vectors = encode_choice(choice)
            if self.action_filter is not None:
                vectors = np.asarray(self.action_filter(vectors, choice), dtype=np.float32)
                if self.store_refused_actions:
                    self._store_refused(observations, self._last_obs_indices)  # type: ignore[arg-type]
        self._last_from_prior = np.zeros(n_envs, dtype=bool)
        if self.behaviour_prior is not None and self.prior_fraction > 0.0:
            vectors, self._last_from_prior = self._prior_actions(observations, vectors)  # type: ignore[arg-type]
        return vectors, vectors.copy()

    def _prior_actions(
        self, observations: dict[str, np.ndarray], vectors: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Replaces each env's action by the behaviour prior's with probability ``prior_fraction``; returns the
        action vectors and which of them (n_envs,) bool the prior chose."""
        if not 0.0 <= self.prior_fraction <= 1.0:
            raise ValueError(f"prior_fraction must be in [0, 1], got {self.prior_fraction}")
        vectors = vectors.copy()
        chosen = self._rng.random(len(vectors)) < self.prior_fraction
        for i in np.flatnonzero(chosen):
            observation = Observation.from_dict({key: np.asarray(value)[i] for key, value in observations.items()})
            action = self.behaviour_prior.act(observation)
            vector = encode_action(action, self.config.legs, self.config.n_object)  # unknown legs raise
            if self.config.motion_policy == "learned" and self.config.exploration_noise > 0.0:
                noise = self._rng.normal(0.0, self.config.exploration_noise, size=3)
                vector[MOTION_SLOTS] = np.clip(vector[MOTION_SLOTS] + noise, -1.0, 1.0)
            vectors[i] = vector
            self.prior_actions += 1
        return vectors, chosen

    def _store_refused(self, observations: dict[str, np.ndarray], indices: IndexArrays) -> None:
        """Queues the action filter's refused actions as wasted steps and stores them n_envs at a time."""
        refused = getattr(self.action_filter, "last_refused", None)
        if refused is None:
            raise ValueError("store_refused_actions needs an action filter that reports the actions it refused "
                             "(a last_refused list of RefusedAction)")
        for item in refused:
            if not isinstance(item, RefusedAction):
                raise TypeError(f"the action filter's last_refused must hold RefusedAction, got {type(item)}")
            if not 0 <= item.env_index < self.n_envs:
                raise ValueError(f"a refused action names env {item.env_index} of {self.n_envs}")
            action = np.asarray(item.action, dtype=np.float32)
            if action.shape != (5,) or not np.all(np.isfinite(action)):
                raise ValueError(f"a refused action must be a finite (5,) action vector, got {action}")
            if not np.isfinite(item.reward):
                raise ValueError(f"a refused action's reward must be finite, got {item.reward}")
            i = item.env_index
            observation = {key: np.array(value[i], copy=True) for key, value in observations.items()}
            step_indices = {key: value[i].copy() for key, value in indices.items()}
            self._refused.append((observation, observation, action, float(item.reward), False, False,
                                  step_indices, step_indices))
        while len(self._refused) >= self.n_envs:
            batch, self._refused = self._refused[: self.n_envs], self._refused[self.n_envs:]
            self._add_extra_transitions(self.replay_buffer, batch)  # type: ignore[arg-type]
            self.refused_transitions += len(batch)

    def _store_transition(
        self,
        replay_buffer: HybridReplayBuffer,  # type: ignore[override]
        buffer_action: np.ndarray,
        new_obs: dict[str, np.ndarray],  # type: ignore[override]
        reward: np.ndarray,
        dones: np.ndarray,
        infos: list[dict[str, Any]],
    ) -> None:
        if self._vec_normalize_env is not None:
            raise ValueError(
                "HybridTD3 does not support VecNormalize: point clouds are normalised per sample"
            )
        new_indices = self.compute_indices(new_obs)
        next_obs = {key: np.array(value, copy=True) for key, value in new_obs.items()}
        next_indices = {key: value.copy() for key, value in new_indices.items()}
        # VecEnvs reset finished envs: new_obs holds the next episode's first observation there, so the
        # transition must use the real terminal observation (and its own indices).
        terminal = [
            i for i, done in enumerate(dones) if done and infos[i].get("terminal_observation") is not None
        ]
        if terminal:
            terminal_obs = {
                key: np.stack([infos[i]["terminal_observation"][key] for i in terminal]) for key in next_obs
            }
            terminal_indices = self.compute_indices(terminal_obs)
            for key in next_obs:
                next_obs[key][terminal] = terminal_obs[key]
            for key in next_indices:
                next_indices[key][terminal] = terminal_indices[key]
        assert self._last_obs_indices is not None
        replay_buffer.add(
            self._last_obs,  # type: ignore[arg-type]
            next_obs,
            buffer_action,
            reward,
            dones,
            infos,
            obs_indices=self._last_obs_indices,
            next_obs_indices=next_indices,
            from_prior=self._last_from_prior,
        )
        if self.goal_relabeller is not None:
            self._collect_for_relabelling(replay_buffer, buffer_action, next_obs, next_indices, reward, dones, infos)
        self._last_from_prior = None
        self._last_obs = new_obs
        self._last_original_obs = new_obs
        self._last_obs_indices = new_indices

    def _collect_for_relabelling(
        self,
        replay_buffer: HybridReplayBuffer,
        buffer_action: np.ndarray,
        next_obs: dict[str, np.ndarray],
        next_indices: IndexArrays,
        reward: np.ndarray,
        dones: np.ndarray,
        infos: list[dict[str, Any]],
    ) -> None:
        """Keeps each env's episode; relabels an ended one and stores its relabelled transitions n_envs at a time."""
        last_obs, last_indices = self._last_obs, self._last_obs_indices
        for i, done in enumerate(dones):
            truncated = bool(done and infos[i].get("TimeLimit.truncated", False))
            transition = EpisodeTransition(
                observation={key: np.array(value[i], copy=True) for key, value in last_obs.items()},  # type: ignore[union-attr]
                next_observation={key: value[i] for key, value in next_obs.items()},
                action=np.array(buffer_action[i], copy=True), reward=float(reward[i]),
                terminated=bool(done) and not truncated, truncated=truncated, info=infos[i])
            self._episodes.setdefault(i, []).append((
                transition,
                {key: value[i].copy() for key, value in last_indices.items()},  # type: ignore[union-attr]
                {key: value[i].copy() for key, value in next_indices.items()}))
            if done:
                self._queue_relabelled(self._episodes.pop(i))
        while len(self._relabelled) >= self.n_envs:
            batch, self._relabelled = self._relabelled[: self.n_envs], self._relabelled[self.n_envs:]
            self._add_relabelled(replay_buffer, batch)

    def _queue_relabelled(self, episode: list[tuple[EpisodeTransition, IndexArrays, IndexArrays]]) -> None:
        """Asks the relabeller for the episode under other goals, checks what it returns and queues it."""
        transitions = [item[0] for item in episode]
        n_object = self.config.n_object
        for relabelled in self.goal_relabeller(transitions):  # type: ignore[misc]
            if not isinstance(relabelled, RelabelledTransition):
                raise TypeError(f"the goal relabeller must return RelabelledTransition, got {type(relabelled)}")
            if not 0 <= relabelled.step < len(episode):
                raise ValueError(f"the goal relabeller returned step {relabelled.step} of an episode of "
                                 f"{len(episode)} transitions")
            for name in ("goal_flow", "next_goal_flow"):
                flow = np.asarray(getattr(relabelled, name))
                if flow.shape != (n_object, 3):
                    raise ValueError(f"the goal relabeller's {name} must have shape ({n_object}, 3), got {flow.shape}")
                if not np.all(np.isfinite(flow)):
                    raise ValueError(f"the goal relabeller's {name} holds NaN or inf")
            if not np.isfinite(relabelled.reward):
                raise ValueError(f"the goal relabeller returned a non-finite reward {relabelled.reward}")
            if relabelled.terminated and relabelled.truncated:
                raise ValueError("a relabelled transition is either terminated or truncated, not both")
            original, indices, next_indices = episode[relabelled.step]
            observation = dict(original.observation) | {"goal_flow": np.asarray(relabelled.goal_flow, np.float32)}
            next_observation = dict(original.next_observation) | {
                "goal_flow": np.asarray(relabelled.next_goal_flow, np.float32)}
            self._relabelled.append((observation, next_observation, original.action, relabelled.reward,
                                     relabelled.terminated, relabelled.truncated, indices, next_indices))

    def _add_relabelled(self, replay_buffer: HybridReplayBuffer, batch: list) -> None:
        """Stores n_envs relabelled transitions as one vector step (never marked as the prior's)."""
        self._add_extra_transitions(replay_buffer, batch)
        self.relabelled_transitions += len(batch)

    @staticmethod
    def _add_extra_transitions(replay_buffer: HybridReplayBuffer, batch: list) -> None:
        """Stores n_envs transitions that no env step produced as one vector step, never marked as the prior's.
        Each item: (observation, next observation, action, reward, terminated, truncated, indices, next indices)."""
        def stack(position: int) -> dict[str, np.ndarray]:
            return {key: np.stack([item[position][key] for item in batch]) for key in batch[0][position]}

        replay_buffer.add(
            stack(0), stack(1), np.stack([item[2] for item in batch]),
            np.array([item[3] for item in batch], dtype=np.float32),
            np.array([item[4] or item[5] for item in batch]),
            [{"TimeLimit.truncated": item[5]} for item in batch],
            obs_indices=stack(6), next_obs_indices=stack(7), from_prior=np.zeros(len(batch), dtype=bool))

    def predict(  # type: ignore[override]
        self,
        observation: dict[str, np.ndarray],
        state: Any = None,
        episode_start: Any = None,
        deterministic: bool = False,
    ) -> tuple[np.ndarray, None]:
        """Action vectors for a (batched or single) observation dict: argmax if deterministic, else softmax."""
        single = np.asarray(observation[OBJECT_POINTS]).ndim == 2
        batch = {k: np.asarray(v)[None] for k, v in observation.items()} if single else observation
        self.policy.set_training_mode(False)
        choice = self.choose(batch, self.compute_indices(batch), deterministic=deterministic, explore=False)
        vectors = encode_choice(choice)
        return (vectors[0] if single else vectors), None

    # -- training -------------------------------------------------------------------------------------------

    def train(self, gradient_steps: int, batch_size: int = 64) -> None:
        """Updates for ``gradient_steps`` env steps at the configured per-env-step rates."""
        cfg = self.config
        self.policy.set_training_mode(True)
        self._update_learning_rate([self.actor.optimizer, self.critic.optimizer])
        self._critic_credit += cfg.critic_updates_per_env_step * gradient_steps
        n_critic = int(self._critic_credit + 1e-9)
        self._critic_credit -= n_critic
        actor_per_critic = cfg.actor_updates_per_env_step / cfg.critic_updates_per_env_step
        target_per_critic = cfg.target_updates_per_env_step / cfg.critic_updates_per_env_step
        critic_losses, actor_losses = [], []
        self._bc_losses, self._margin_losses = [], []
        for _ in range(n_critic):
            data = self.replay_buffer.sample(batch_size)
            critic_losses.append(self.critic_update(data))
            self._n_updates += 1
            self._actor_credit += actor_per_critic
            while self._actor_credit >= 1.0 - 1e-9:
                self._actor_credit -= 1.0
                actor_losses.append(self.actor_update(data))
            self._target_credit += target_per_critic
            while self._target_credit >= 1.0 - 1e-9:
                self._target_credit -= 1.0
                self.target_update()
        if critic_losses:
            self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
            self.logger.record("train/critic_loss", float(np.mean(critic_losses)))
        if actor_losses:
            self.logger.record("train/actor_loss", float(np.mean(actor_losses)))
        if self._bc_losses:
            self.logger.record("train/prior_bc_loss", float(np.mean(self._bc_losses)))
        if self._margin_losses:
            self.logger.record("train/prior_margin_loss", float(np.mean(self._margin_losses)))

    def critic_update(self, data: HybridReplayBufferSamples) -> float:
        """One twin-critic gradient step; returns the loss."""
        cfg = self.config
        with torch.no_grad():
            next_inputs = prepare_inputs(data.next_observations, cfg.network.flow_scale)
            if cfg.motion_policy == "flow":
                next_motion = flow_motion_map(
                    data.next_observations["goal_flow"], len(cfg.legs), cfg.flow_motion_scale
                )
            else:
                next_motion = self.actor_target(next_inputs, data.next_indices)
                noise = (torch.randn_like(next_motion) * self.target_policy_noise).clamp(
                    -self.target_noise_clip, self.target_noise_clip
                )
                next_motion = (next_motion + noise).clamp(-1.0, 1.0)
            next_motion, next_allowed = apply_map_constraint(self.map_constraint, data.next_observations,
                                                             next_motion)
            next_q1, next_q2 = self.critic_target(next_inputs, data.next_indices, next_motion)[:2]
            target = critic_target_values(
                data.rewards,
                data.dones,
                next_q1,
                next_q2,
                beta=self.beta,
                gamma=self.gamma,
                q_clamp=cfg.q_clamp,
                uniform_location=cfg.location_policy == "random",
                allowed=next_allowed,
            )
        point = data.actions[:, POINT_INDEX_SLOT].round().long()
        leg = data.actions[:, LEG_INDEX_SLOT].round().long()
        motion = data.actions[:, MOTION_SLOTS]
        # Only the stored point's feature is needed: propagate the last PointNet++ level to that point alone.
        features = self.critic.point_features(data.observations, data.indices, targets=point.unsqueeze(1))[
            :, 0
        ]
        current = self.critic.q_at(features, motion, leg)
        loss = sum(F.mse_loss(q, target) for q in current)
        loss = _with_weighted_term(loss, self._prior_margin_loss(data), self.prior_margin_weight, self._margin_losses)
        self.critic.optimizer.zero_grad()
        loss.backward()
        self.critic.optimizer.step()
        return float(loss.item())

    def actor_update(self, data: HybridReplayBufferSamples) -> float:
        """One actor step on -Σ softmax(Q1/β)·Q1 over object points and legs; returns the loss."""
        if self.config.motion_policy == "flow":
            return 0.0  # the flow baseline has no actor to train
        inputs = prepare_inputs(data.observations, self.config.network.flow_scale)
        motion = self.actor(inputs, data.indices)
        executed, allowed = apply_map_constraint(self.map_constraint, data.observations, motion)
        with torch.no_grad():  # critic features do not depend on the motion
            features = self.critic.point_features(inputs, data.indices)
        q1 = self.critic.q_maps(features, executed, n_heads=1)[0]
        # the random-location baseline trains the motion for a uniformly chosen location
        loss = -location_expectation(q1, self.beta, allowed=allowed,
                                     uniform=self.config.location_policy == "random").mean()
        loss = _with_weighted_term(loss, self._prior_bc_loss(motion, data), self.prior_bc_weight, self._bc_losses)
        self.actor.optimizer.zero_grad()
        loss.backward()
        self.actor.optimizer.step()
        self.critic.optimizer.zero_grad(
            set_to_none=True
        )  # drop the head gradients the actor loss left behind
        self._n_actor_updates += 1
        return float(loss.item())

    def _prior_margin_loss(self, data: HybridReplayBufferSamples) -> torch.Tensor | None:
        """DQfD's large-margin loss over locations on the batch's prior transitions, summed over the critic heads
        (each head's map at the actor's motions, the prior's location at its stored motion); None when the term is
        off or the batch holds no prior transition."""
        for name, value in (("prior_margin_weight", self.prior_margin_weight), ("prior_margin", self.prior_margin)):
            if not np.isfinite(value) or value < 0.0:
                raise ValueError(f"{name} must be a finite number >= 0, got {value}")
        if self.prior_margin_weight == 0.0 or data.from_prior is None:
            return None
        mask = data.from_prior.reshape(-1) > 0.5
        if not bool(mask.any()):
            return None
        observations = {key: value[mask] for key, value in data.observations.items()}
        indices = {key: value[mask] for key, value in data.indices.items()}
        with torch.no_grad():  # the margin ranks locations; the motions are the actor's, not trained here
            if self.config.motion_policy == "flow":
                motion = flow_motion_map(observations["goal_flow"], len(self.config.legs),
                                         self.config.flow_motion_scale)
            else:
                motion = self.actor(prepare_inputs(observations, self.config.network.flow_scale), indices)
        features = self.critic.point_features(observations, indices)
        rows = torch.arange(features.shape[0], device=features.device)
        point = data.actions[mask, POINT_INDEX_SLOT].round().long()
        leg = data.actions[mask, LEG_INDEX_SLOT].round().long()
        prior_q = self.critic.q_at(features[rows, point], data.actions[mask][:, MOTION_SLOTS], leg)
        total = torch.zeros((), device=features.device)
        for q_map, q_prior in zip(self.critic.q_maps(features, motion), prior_q, strict=True):
            candidates = (q_map + self.prior_margin).clone()
            candidates[rows, point, leg] = q_prior  # the prior's own location carries no margin
            total = total + (candidates.reshape(len(rows), -1).max(dim=1).values - q_prior).mean()
        return total

    def _prior_bc_loss(self, motion: torch.Tensor, data: HybridReplayBufferSamples) -> torch.Tensor | None:
        """Mean squared distance (motion units) between the actor's motion map (B, N_o, L, 3) at each prior
        transition's stored point and leg and the motion stored there; None when the term is off or the batch
        holds no prior transition."""
        if not np.isfinite(self.prior_bc_weight) or self.prior_bc_weight < 0.0:
            raise ValueError(f"prior_bc_weight must be a finite number >= 0, got {self.prior_bc_weight}")
        if self.prior_bc_weight == 0.0 or data.from_prior is None:
            return None
        mask = data.from_prior.reshape(-1) > 0.5
        if not bool(mask.any()):
            return None
        rows = torch.arange(motion.shape[0], device=motion.device)[mask]
        point = data.actions[mask, POINT_INDEX_SLOT].round().long()
        leg = data.actions[mask, LEG_INDEX_SLOT].round().long()
        chosen = motion[rows, point, leg]
        return ((chosen - data.actions[mask][:, MOTION_SLOTS]) ** 2).sum(dim=1).mean()

    def target_update(self) -> None:
        """Polyak-average both targets."""
        polyak_update(self.critic.parameters(), self.critic_target.parameters(), self.tau)
        polyak_update(self.actor.parameters(), self.actor_target.parameters(), self.tau)
        self._n_target_updates += 1

    # -- persistence ----------------------------------------------------------------------------------------

    def _excluded_save_params(self) -> list[str]:
        # The rollout hooks and the prior's settings belong to a run, not to the model: set them after loading.
        return [*super()._excluded_save_params(), "_last_obs_indices", "action_filter", "behaviour_prior",
                "prior_bc_weight", "prior_margin_weight", "prior_margin", "_last_from_prior", "_bc_losses",
                "_margin_losses", "map_constraint", "goal_relabeller", "_episodes", "_relabelled",
                "store_refused_actions", "refused_transitions", "_refused"]

    def to_policy(self) -> Any:
        """Inference :class:`pcpolicy.Policy` with a copy of the current actor and critic, acting under this
        model's map constraint."""
        from .policy import Policy

        policy = Policy.from_networks(self.config, self.actor, self.critic)
        policy.map_constraint = self.map_constraint
        return policy

    def init_from_policy(self, policy: Any) -> None:
        """Start from a trained :class:`pcpolicy.Policy`: copy its actor and critic into the online and target
        networks (fine-tuning on a new task). Optimisers, replay buffer and counters stay fresh.

        This model's legs may be a subset of the policy's (e.g. ("FL",) from an ("FL", "FR") policy, the
        left-leg-only ablation): the shared backbone and hidden layers are copied and only those legs' output rows.

        Raises ValueError when a leg of this model is not one of the policy's, or the network or number of
        critics differ.
        """
        mine, theirs = self.config, policy.config
        missing = [leg for leg in mine.legs if leg not in theirs.legs]
        if missing:
            raise ValueError(f"cannot initialise legs {mine.legs} from a policy for legs {theirs.legs}: "
                             f"it has no {missing}")
        if theirs.network != mine.network:
            raise ValueError("cannot initialise from a policy with another network configuration "
                             f"({theirs.network} vs {mine.network})")
        if policy.critic.n_critics != self.critic.n_critics:
            raise ValueError(f"cannot initialise from a policy with {policy.critic.n_critics} critics: "
                             f"this model has {self.critic.n_critics}")
        leg_indices = [list(theirs.legs).index(leg) for leg in mine.legs]
        for online, target, trained in ((self.actor, self.actor_target, policy.actor),
                                        (self.critic, self.critic_target, policy.critic)):
            state = leg_subset_state(trained, leg_indices)
            online.load_state_dict(state)
            target.load_state_dict(state)  # load_state_dict copies: online and target stay separate

    def save_training_state(self, directory: str | pathlib.Path) -> pathlib.Path:
        """Write model.zip (networks, optimisers, counters), replay_buffer.pkl and policy.pt to ``directory``."""
        directory = pathlib.Path(directory)
        directory.mkdir(parents=True, exist_ok=True)
        self.save(directory / "model.zip")
        self.save_replay_buffer(directory / "replay_buffer.pkl")
        self.to_policy().save(directory / "policy.pt")
        return directory

    @classmethod
    def load_training_state(
        cls, directory: str | pathlib.Path, env: Any, device: torch.device | str = "cpu"
    ) -> HybridTD3:
        """Resume from :meth:`save_training_state`: continue with ``model.learn(..., reset_num_timesteps=False)``."""
        directory = pathlib.Path(directory)
        model = cls.load(directory / "model.zip", env=env, device=device)
        model.load_replay_buffer(directory / "replay_buffer.pkl")
        model._last_obs = None  # the env is fresh: start a new episode (counters and buffer carry over)
        model._last_obs_indices = None
        return model

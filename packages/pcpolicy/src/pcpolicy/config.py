"""Frozen configuration: PointNet++ backbone, actor/critic maps, and HybridTD3 training.

Two shipped network scales: :func:`paper_network_config` (PyTorch Geometric's PointNet++ segmentation layout
with 128-D per-point features and an MLP [128, 128, 128], as the paper uses) and :func:`cpu_network_config`
(same structure, narrower, fewer neighbours; trains on a 2-core CPU).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any

from .spaces import DEFAULT_N_BACKGROUND, DEFAULT_N_OBJECT


@dataclass(frozen=True, kw_only=True)
class SetAbstractionConfig:
    """One PointNet++ set-abstraction level; ``ratio=None`` groups all points into one global feature."""

    ratio: float | None
    radius: float = 0.0  # in normalised coordinates (cloud centred, max |coordinate| = 1)
    n_neighbours: int = 0
    mlp: tuple[int, ...] = (64,)

    def __post_init__(self) -> None:
        if self.ratio is not None:
            if not 0.0 < self.ratio <= 1.0:
                raise ValueError(f"set-abstraction ratio must be in (0, 1], got {self.ratio}")
            if self.radius <= 0.0 or self.n_neighbours < 1:
                raise ValueError("a local set-abstraction level needs radius > 0 and n_neighbours >= 1")
        if not self.mlp or min(self.mlp) < 1:
            raise ValueError(f"mlp widths must be positive, got {self.mlp}")

    def n_centres(self, n_points: int) -> int:
        """Centres sampled from ``n_points`` input points (1 for the global level)."""
        if self.ratio is None:
            return 1
        return max(1, min(n_points, int(round(self.ratio * n_points))))


@dataclass(frozen=True, kw_only=True)
class FeaturePropagationConfig:
    """One feature-propagation level: inverse-distance interpolation from ``k`` coarse neighbours + MLP."""

    k: int = 3
    mlp: tuple[int, ...] = (128,)

    def __post_init__(self) -> None:
        if self.k < 1:
            raise ValueError(f"k must be >= 1, got {self.k}")
        if not self.mlp or min(self.mlp) < 1:
            raise ValueError(f"mlp widths must be positive, got {self.mlp}")


@dataclass(frozen=True, kw_only=True)
class BackboneConfig:
    """PointNet++ segmentation backbone: ``fp[i]`` propagates level i+1 back to level i (deepest first)."""

    set_abstraction: tuple[SetAbstractionConfig, ...]
    feature_propagation: tuple[FeaturePropagationConfig, ...]

    def __post_init__(self) -> None:
        if len(self.set_abstraction) != len(self.feature_propagation) or not self.set_abstraction:
            raise ValueError("need one feature-propagation level per set-abstraction level (at least one)")
        if self.set_abstraction[0].ratio is None:
            raise ValueError("the first set-abstraction level must be local (ratio not None)")
        for sa in self.set_abstraction[:-1]:
            if sa.ratio is None:
                raise ValueError("only the last set-abstraction level may be global (ratio=None)")

    @property
    def out_features(self) -> int:
        """Width of the per-point feature the backbone returns."""
        return self.feature_propagation[0].mlp[-1]


@dataclass(frozen=True, kw_only=True)
class NetworkConfig:
    """Actor-map and critic-map networks (same backbone layout for both, separate weights)."""

    name: str
    backbone: BackboneConfig
    head_mlp: tuple[int, ...] = (128, 128, 128)
    #: Goal flow is multiplied by this before entering the network (metres -> roughly unit scale).
    flow_scale: float = 10.0


def paper_network_config() -> NetworkConfig:
    """Paper scale: PyG PointNet++ segmentation (SA 0.2/0.2, 0.25/0.4, global; FP 1,3,3), 128-D, MLP 3x128."""
    return NetworkConfig(
        name="paper",
        backbone=BackboneConfig(
            set_abstraction=(
                SetAbstractionConfig(ratio=0.2, radius=0.2, n_neighbours=64, mlp=(64, 64, 128)),
                SetAbstractionConfig(ratio=0.25, radius=0.4, n_neighbours=64, mlp=(128, 128, 256)),
                SetAbstractionConfig(ratio=None, mlp=(256, 512, 1024)),
            ),
            feature_propagation=(
                FeaturePropagationConfig(k=3, mlp=(128, 128, 128)),
                FeaturePropagationConfig(k=3, mlp=(256, 128)),
                FeaturePropagationConfig(k=1, mlp=(256, 256)),
            ),
        ),
        head_mlp=(128, 128, 128),
    )


def cpu_network_config() -> NetworkConfig:
    """CPU scale: same three-level layout, 1/16 and 1/4 sampling, one-layer MLPs; 32-D per-point features."""
    return NetworkConfig(
        name="cpu",
        backbone=BackboneConfig(
            set_abstraction=(
                SetAbstractionConfig(ratio=1 / 16, radius=0.2, n_neighbours=16, mlp=(32,)),
                SetAbstractionConfig(ratio=0.25, radius=0.4, n_neighbours=8, mlp=(64,)),
                SetAbstractionConfig(ratio=None, mlp=(128,)),
            ),
            feature_propagation=(
                FeaturePropagationConfig(k=3, mlp=(32,)),
                FeaturePropagationConfig(k=3, mlp=(64,)),
                FeaturePropagationConfig(k=1, mlp=(64,)),
            ),
        ),
        head_mlp=(32, 32),
    )


NETWORK_CONFIGS = {"paper": paper_network_config, "cpu": cpu_network_config}


def network_config(name: str) -> NetworkConfig:
    """Shipped network configuration by name ("paper" or "cpu")."""
    try:
        return NETWORK_CONFIGS[name]()
    except KeyError:
        raise ValueError(f"unknown network config {name!r}; choose from {sorted(NETWORK_CONFIGS)}") from None


@dataclass(frozen=True, kw_only=True)
class HybridTD3Config:
    """HybridTD3 settings; defaults are the paper's Table 4 (update rates per env step, clamp, lr, batch)."""

    legs: tuple[str, ...] = ("FL",)
    n_object: int = DEFAULT_N_OBJECT
    n_background: int = DEFAULT_N_BACKGROUND
    network: NetworkConfig = field(default_factory=cpu_network_config)
    #: Location temperature; None -> the paper's 0.1 for one leg, 0.05 with leg selection.
    beta: float | None = None
    #: Probability of a uniformly random location (point and leg) during training after warm-up.
    epsilon: float = 0.1
    #: Std of Gaussian exploration noise on the motion during training after warm-up (motion units).
    exploration_noise: float = 0.1
    target_policy_noise: float = 0.2
    target_noise_clip: float = 0.5
    learning_rate: float = 1e-4
    batch_size: int = 64
    gamma: float = 0.99
    tau: float = 0.005
    buffer_size: int = 100_000
    learning_starts: int = 10_000
    critic_updates_per_env_step: float = 2.0
    actor_updates_per_env_step: float = 0.5
    target_updates_per_env_step: float = 0.5
    q_clamp: tuple[float, float] = (-20.0, 0.0)
    #: "learned" (HybridTD3) or "random": the paper's random-location baseline, trained with uniform locations.
    location_policy: str = "learned"
    #: "learned" (actor map) or "flow": the paper's flow baseline, motion = goal flow / flow_motion_scale.
    motion_policy: str = "learned"
    #: Metres of executed motion per unit motion (the executor's scale); used by motion_policy="flow".
    flow_motion_scale: float = 0.12

    def __post_init__(self) -> None:
        if self.location_policy not in ("learned", "random"):
            raise ValueError(f"location_policy must be 'learned' or 'random', got {self.location_policy!r}")
        if self.motion_policy not in ("learned", "flow"):
            raise ValueError(f"motion_policy must be 'learned' or 'flow', got {self.motion_policy!r}")
        if self.flow_motion_scale <= 0:
            raise ValueError(f"flow_motion_scale must be > 0, got {self.flow_motion_scale}")
        if not self.legs or len(set(self.legs)) != len(self.legs):
            raise ValueError(f"legs must be distinct and non-empty, got {self.legs}")
        if self.beta is not None and self.beta <= 0:
            raise ValueError(f"beta must be > 0, got {self.beta}")
        if not 0.0 <= self.epsilon <= 1.0:
            raise ValueError(f"epsilon must be in [0, 1], got {self.epsilon}")
        if self.critic_updates_per_env_step <= 0:
            raise ValueError("critic_updates_per_env_step must be > 0")
        if self.actor_updates_per_env_step < 0 or self.target_updates_per_env_step < 0:
            raise ValueError("actor/target update rates must be >= 0")
        if self.q_clamp[0] >= self.q_clamp[1]:
            raise ValueError(f"q_clamp must be (low, high) with low < high, got {self.q_clamp}")

    @property
    def location_temperature(self) -> float:
        """β actually used: the configured one or the paper's default for this number of legs."""
        if self.beta is not None:
            return self.beta
        return 0.1 if len(self.legs) == 1 else 0.05


def default_config(legs: tuple[str, ...] = ("FL",), scale: str = "cpu", **overrides: Any) -> HybridTD3Config:
    """Paper hyperparameters with the named network scale; ``overrides`` replace single fields."""
    return HybridTD3Config(legs=tuple(legs), network=network_config(scale), **overrides)


# --- (de)serialisation for checkpoints: plain dicts of builtins -------------------------------------------


def config_to_dict(config: HybridTD3Config) -> dict[str, Any]:
    """Nested builtins (tuples become lists) for checkpoints and JSON."""
    return dataclasses.asdict(config)


def _tuple(value: Any) -> tuple:
    return tuple(value) if isinstance(value, (list, tuple)) else value


def config_from_dict(data: dict[str, Any]) -> HybridTD3Config:
    """Inverse of :func:`config_to_dict`."""
    data = dict(data)
    net = dict(data.pop("network"))
    bb = dict(net.pop("backbone"))
    backbone = BackboneConfig(
        set_abstraction=tuple(
            SetAbstractionConfig(**{**sa, "mlp": _tuple(sa["mlp"])}) for sa in bb["set_abstraction"]
        ),
        feature_propagation=tuple(
            FeaturePropagationConfig(**{**fp, "mlp": _tuple(fp["mlp"])}) for fp in bb["feature_propagation"]
        ),
    )
    network = NetworkConfig(backbone=backbone, **{**net, "head_mlp": _tuple(net["head_mlp"])})
    data["legs"] = _tuple(data["legs"])
    data["q_clamp"] = _tuple(data["q_clamp"])
    return HybridTD3Config(network=network, **data)

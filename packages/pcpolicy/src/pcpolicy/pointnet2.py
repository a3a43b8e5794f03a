"""PointNet++ segmentation backbone in plain torch (Qi et al. 2017), with reusable sampling indices.

Every function works on batched tensors: points ``(B, N, 3)`` float32 in normalised coordinates (per sample:
centred on the mean of all points, divided by the largest absolute coordinate), features ``(B, N, C)``.

Farthest-point sampling, ball query and the k-nearest interpolation neighbours depend only on the points, not
on the network weights, so :func:`compute_sampling_indices` runs them once per observation; the result (a dict
of tensors, see :func:`sampling_index_shapes`) is passed to :meth:`PointNet2Segmentation.forward` and can be
stored with a transition in a replay buffer so that training passes never recompute them.
"""

from __future__ import annotations

import torch
from torch import nn

from .config import BackboneConfig

_INVERSE_DISTANCE_EPS = 1e-8


def batched_gather(values: torch.Tensor, index: torch.Tensor) -> torch.Tensor:
    """values (B, N, C), index (B, *S) long in [0, N) -> (B, *S, C)."""
    batch, n_points, channels = values.shape
    offsets = (torch.arange(batch, device=index.device) * n_points).view(batch, *([1] * (index.ndim - 1)))
    flat = values.reshape(batch * n_points, channels).index_select(0, (index + offsets).reshape(-1))
    return flat.reshape(*index.shape, channels)


def normalise_points(points: torch.Tensor) -> torch.Tensor:
    """Per-sample normalisation as HACMan: subtract the mean, divide by the max absolute coordinate."""
    centred = points - points.mean(dim=1, keepdim=True)
    scale = centred.abs().amax(dim=(1, 2), keepdim=True).clamp_min(1e-6)
    return centred / scale


def farthest_point_sample(points: torch.Tensor, n_samples: int) -> torch.Tensor:
    """points (B, N, 3) -> (B, n_samples) long indices; deterministic, starts from point 0 of each sample."""
    batch, n_points, _ = points.shape
    if not 1 <= n_samples <= n_points:
        raise ValueError(f"cannot sample {n_samples} of {n_points} points")
    indices = torch.zeros(batch, n_samples, dtype=torch.long, device=points.device)
    nearest = torch.full((batch, n_points), float("inf"), device=points.device)
    farthest = torch.zeros(batch, dtype=torch.long, device=points.device)
    rows = torch.arange(batch, device=points.device)
    for i in range(n_samples):
        indices[:, i] = farthest
        centre = points[rows, farthest].unsqueeze(1)
        nearest = torch.minimum(nearest, ((points - centre) ** 2).sum(-1))
        farthest = nearest.argmax(dim=1)
    return indices


def ball_query(points: torch.Tensor, centres: torch.Tensor, radius: float, n_neighbours: int) -> torch.Tensor:
    """Up to ``n_neighbours`` nearest points within ``radius`` of each centre; (B, M, K) long indices.

    Slots with no point inside the ball repeat the nearest point (the centre itself when it is one of the
    points), so max-pooling over the neighbourhood is unaffected by padding.
    """
    distance2 = torch.cdist(centres, points).pow(2)
    k = min(n_neighbours, points.shape[1])
    masked = distance2.masked_fill(distance2 > radius * radius, float("inf"))
    values, indices = masked.topk(k, dim=-1, largest=False)
    nearest = distance2.argmin(dim=-1, keepdim=True).expand_as(indices)
    return torch.where(torch.isinf(values), nearest, indices)


def interpolation_neighbours(
    targets: torch.Tensor, sources: torch.Tensor, k: int
) -> tuple[torch.Tensor, torch.Tensor]:
    """k nearest ``sources`` (B, M, 3) of each target (B, T, 3): indices (B, T, k) and inverse-distance weights."""
    k = min(k, sources.shape[1])
    distance2 = torch.cdist(targets, sources).pow(2)
    values, indices = distance2.topk(k, dim=-1, largest=False)
    weights = 1.0 / (values + _INVERSE_DISTANCE_EPS)
    weights = weights / weights.sum(dim=-1, keepdim=True)
    return indices, weights


def sampling_index_shapes(
    config: BackboneConfig, n_points: int, n_targets: int
) -> dict[str, tuple[tuple[int, ...], str]]:
    """Name -> (per-sample shape, "index" | "weight") of what :func:`compute_sampling_indices` returns."""
    shapes: dict[str, tuple[tuple[int, ...], str]] = {}
    level_sizes = [n_points]
    for i, sa in enumerate(config.set_abstraction):
        n_centres = sa.n_centres(level_sizes[-1])
        if sa.ratio is not None:
            k = min(sa.n_neighbours, level_sizes[-1])
            shapes[f"sa{i}_centres"] = ((n_centres,), "index")
            shapes[f"sa{i}_neighbours"] = ((n_centres, k), "index")
        level_sizes.append(n_centres)
    for i, fp in enumerate(config.feature_propagation):
        if config.set_abstraction[i].ratio is None:
            continue  # propagating a global feature is a broadcast: nothing to look up
        n_target = n_targets if i == 0 else level_sizes[i]
        k = min(fp.k, level_sizes[i + 1])
        shapes[f"fp{i}_index"] = ((n_target, k), "index")
        shapes[f"fp{i}_weight"] = ((n_target, k), "weight")
    return shapes


@torch.no_grad()
def compute_sampling_indices(
    points: torch.Tensor, config: BackboneConfig, n_targets: int
) -> dict[str, torch.Tensor]:
    """All sampling/grouping/interpolation indices for normalised points (B, N, 3).

    The first ``n_targets`` points (the object points) are those the backbone returns features for.
    """
    if points.ndim != 3 or points.shape[-1] != 3:
        raise ValueError(f"points must have shape (B, N, 3), got {tuple(points.shape)}")
    if not 1 <= n_targets <= points.shape[1]:
        raise ValueError(f"n_targets must be in [1, {points.shape[1]}], got {n_targets}")
    out: dict[str, torch.Tensor] = {}
    levels = [points]
    for i, sa in enumerate(config.set_abstraction):
        level = levels[-1]
        if sa.ratio is None:
            levels.append(level.mean(dim=1, keepdim=True))
            continue
        centres = farthest_point_sample(level, sa.n_centres(level.shape[1]))
        centre_points = batched_gather(level, centres)
        out[f"sa{i}_centres"] = centres
        out[f"sa{i}_neighbours"] = ball_query(level, centre_points, sa.radius, sa.n_neighbours)
        levels.append(centre_points)
    for i, fp in enumerate(config.feature_propagation):
        if config.set_abstraction[i].ratio is None:
            continue
        targets = levels[i][:, :n_targets] if i == 0 else levels[i]
        index, weight = interpolation_neighbours(targets, levels[i + 1], fp.k)
        out[f"fp{i}_index"] = index
        out[f"fp{i}_weight"] = weight
    return out


def shared_mlp(widths: tuple[int, ...], in_features: int) -> nn.Sequential:
    """Per-point MLP (Linear + ReLU on the last axis), as PointNet's shared 1x1 convolutions."""
    layers: list[nn.Module] = []
    for width in widths:
        layers += [nn.Linear(in_features, width), nn.ReLU()]
        in_features = width
    return nn.Sequential(*layers)


class SetAbstraction(nn.Module):
    """Group neighbours of sampled centres, run a shared MLP on [relative xyz, features], max-pool.

    The first MLP layer is linear, so it runs once per point on [xyz, features] before grouping and the
    centre's share (W_xyz @ centre) is subtracted after: identical to Linear(cat(xyz - centre, features)),
    with K times fewer rows.
    """

    def __init__(self, in_features: int, mlp: tuple[int, ...], global_pool: bool):
        super().__init__()
        self.global_pool = global_pool
        self.first = nn.Linear(in_features + 3, mlp[0])
        # Layers after the first; the last ReLU is applied after max-pooling (ReLU is monotonic, so
        # max(relu(x)) == relu(max(x))) to save a pass over the largest (B, M, K, C) tensor.
        hidden = shared_mlp(mlp[1:], mlp[0])
        self.rest = nn.Sequential(nn.ReLU(), *list(hidden)[:-1]) if len(mlp) > 1 else None

    def forward(
        self,
        points: torch.Tensor,
        features: torch.Tensor,
        centres: torch.Tensor | None = None,
        neighbours: torch.Tensor | None = None,
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """points (B,N,3), features (B,N,C) -> centre points (B,M,3) and features (B,M,C')."""
        per_point = self.first(torch.cat([points, features], dim=-1))
        xyz_weight = self.first.weight[:, :3]
        if self.global_pool:
            centre_points = points.mean(dim=1, keepdim=True)
            grouped, neighbours = per_point, None
        else:
            assert centres is not None and neighbours is not None
            centre_points = batched_gather(points, centres)
            grouped = batched_gather(per_point, neighbours)
        centre_term = centre_points @ xyz_weight.T  # (B, M, C): the centre's share of the first layer
        if self.rest is None:
            # One linear layer: the centre's share is constant over the neighbourhood, subtract it after max.
            pooled = grouped.amax(dim=1, keepdim=True) if self.global_pool else grouped.amax(dim=2)
            return centre_points, torch.relu(pooled - centre_term)
        dim = 1 if self.global_pool else 2
        hidden = self.rest(grouped - (centre_term if self.global_pool else centre_term.unsqueeze(2)))
        return centre_points, torch.relu(hidden.amax(dim=dim, keepdim=self.global_pool))


class FeaturePropagation(nn.Module):
    """Interpolate coarse features to finer points (inverse distance), concatenate skip features, MLP.

    The first layer is linear, so it is applied to the coarse points before interpolating (fewer rows) and
    to the skip features separately: identical to Linear(cat(interpolated, skip)), only cheaper.
    """

    def __init__(self, coarse_features: int, skip_features: int, mlp: tuple[int, ...]):
        super().__init__()
        self.coarse_projection = nn.Linear(coarse_features, mlp[0], bias=False)
        self.skip_projection = nn.Linear(skip_features, mlp[0])
        self.mlp = nn.Sequential(nn.ReLU(), *shared_mlp(mlp[1:], mlp[0]))

    def forward(
        self,
        coarse: torch.Tensor,
        skip: torch.Tensor,
        index: torch.Tensor | None = None,
        weight: torch.Tensor | None = None,
    ) -> torch.Tensor:
        """coarse (B,M,C), skip (B,T,Cs), index/weight (B,T,k) (None: broadcast a global feature)."""
        projected = self.coarse_projection(coarse)
        if index is None:
            interpolated = projected.expand(-1, skip.shape[1], -1)
        else:
            # A dense (T, M) interpolation matrix and one bmm beat gathering k rows per target on CPU.
            matrix = projected.new_zeros(index.shape[0], index.shape[1], projected.shape[1])
            interpolated = matrix.scatter_add_(2, index, weight) @ projected
        return self.mlp(interpolated + self.skip_projection(skip))


class PointNet2Segmentation(nn.Module):
    """Per-point features for the first ``n_targets`` points from normalised points + input features."""

    def __init__(self, config: BackboneConfig, in_features: int):
        super().__init__()
        self.config = config
        self.in_features = in_features
        self.set_abstraction = nn.ModuleList()
        widths = [in_features]
        for sa in config.set_abstraction:
            self.set_abstraction.append(SetAbstraction(widths[-1], sa.mlp, global_pool=sa.ratio is None))
            widths.append(sa.mlp[-1])
        # fp[i] maps level i+1 (already propagated, width of fp[i+1] or of the deepest SA) to level i. The
        # level-0 skip is [xyz, input features]: without its own position a point's feature would only be
        # interpolated from the coarse centres, and points of one face would look alike.
        self.feature_propagation = nn.ModuleList([None] * len(config.feature_propagation))  # type: ignore[list-item]
        coarse = widths[-1]
        for i in reversed(range(len(config.feature_propagation))):
            fp = config.feature_propagation[i]
            skip_width = widths[i] + 3 if i == 0 else widths[i]
            self.feature_propagation[i] = FeaturePropagation(coarse, skip_width, fp.mlp)
            coarse = fp.mlp[-1]

    @property
    def out_features(self) -> int:
        """Width of the returned per-point features."""
        return self.config.out_features

    def forward(
        self,
        points: torch.Tensor,
        features: torch.Tensor,
        indices: dict[str, torch.Tensor],
        targets: torch.Tensor | None = None,
    ) -> torch.Tensor:
        """Features (B, T, F) of the target points.

        points (B, N, 3) normalised; features (B, N, C); ``indices`` from :func:`compute_sampling_indices`;
        ``targets`` (B, T) long indices into the first ``n_targets`` points (default: all of them).
        """
        level_points, level_features = [points], [features]
        skip0 = torch.cat([points, features], dim=-1)
        for i, layer in enumerate(self.set_abstraction):
            if layer.global_pool:
                p, f = layer(level_points[-1], level_features[-1])
            else:
                p, f = layer(
                    level_points[-1],
                    level_features[-1],
                    indices[f"sa{i}_centres"],
                    indices[f"sa{i}_neighbours"],
                )
            level_points.append(p)
            level_features.append(f)
        propagated = level_features[-1]
        for i in reversed(range(len(self.feature_propagation))):
            layer = self.feature_propagation[i]
            index = indices.get(f"fp{i}_index")
            weight = indices.get(f"fp{i}_weight")
            skip = skip0 if i == 0 else level_features[i]
            if i == 0:
                n_targets = index.shape[1] if index is not None else None
                if targets is None:
                    skip = skip[:, :n_targets] if n_targets is not None else skip
                else:
                    skip = batched_gather(skip, targets)
                    if index is not None:
                        index = torch.gather(index, 1, targets.unsqueeze(-1).expand(-1, -1, index.shape[-1]))
                        weight = torch.gather(
                            weight, 1, targets.unsqueeze(-1).expand(-1, -1, weight.shape[-1])
                        )
            propagated = layer(propagated, skip, index, weight)
        return propagated

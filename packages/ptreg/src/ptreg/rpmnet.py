"""RPM-Net (Yew & Lee, CVPR 2020) in plain torch, sized for a 2-core CPU.

Published design, smaller widths: per-point features from the point's xyz, its neighbours' offsets and
point-pair features (PPF, needs normals) in a ball, pooled by a shared MLP; a parameter network that
predicts the annealing parameters (alpha, beta) from both clouds at each iteration; a soft assignment by
Sinkhorn normalisation with a slack row and column (outliers); a rigid transform by weighted SVD
(Kabsch) on the soft correspondences; several iterations, each re-extracting the moved source's
features. Things that do not change under a rigid motion are computed once per call: the source and
target neighbourhoods, the PPF channels, and the target's features (shared by all iterations and by all
hypotheses of a batch).
"""

from __future__ import annotations

import json
import os
from dataclasses import asdict, dataclass

import torch
from torch import nn


@dataclass(frozen=True, kw_only=True)
class RPMNetConfig:
    """Network sizes; clouds are in the shared unit-sphere frame (radius 1 for the full target)."""

    radius: float = 0.3
    n_neighbours: int = 16
    prepool: tuple[int, ...] = (32, 32, 64)
    postpool: tuple[int, ...] = (64, 48)
    param_widths: tuple[int, ...] = (32, 64, 128)
    param_head: tuple[int, ...] = (64,)
    groups: int = 8
    sinkhorn_iters: int = 5
    n_source: int = 256
    n_target: int = 384


def default_config() -> RPMNetConfig:
    """Return the shipped network configuration."""
    return RPMNetConfig()


def _mlp(widths: list[int], groups: int, last_plain: bool = False) -> nn.Sequential:
    """Shared per-point MLP on channels-first tensors (B, C, L): 1x1 convolutions, GroupNorm, ReLU."""
    layers: list[nn.Module] = []
    for i in range(len(widths) - 1):
        layers.append(nn.Conv1d(widths[i], widths[i + 1], 1))
        if last_plain and i == len(widths) - 2:
            break
        layers.append(nn.GroupNorm(groups, widths[i + 1]))
        layers.append(nn.ReLU(inplace=True))
    return nn.Sequential(*layers)


def knn_ball(xyz: torch.Tensor, radius: float, k: int) -> torch.Tensor:
    """Return (B, N, k) neighbour indices: the k nearest, those beyond `radius` replaced by the nearest.

    Equivalent to a nearest-first ball query; rigid-motion invariant, so computed once per cloud.
    """
    k = min(k, xyz.shape[1])
    dist = torch.cdist(xyz, xyz)
    d, idx = torch.topk(dist, k, dim=-1, largest=False)
    return torch.where(d > radius, idx[..., :1].expand_as(idx), idx)


def _gather(x: torch.Tensor, idx: torch.Tensor) -> torch.Tensor:
    """x (B, N, C), idx (B, N, K) -> (B, N, K, C)."""
    b, n, k = idx.shape
    flat = idx.reshape(b, n * k, 1).expand(-1, -1, x.shape[-1])
    return torch.gather(x, 1, flat).reshape(b, n, k, x.shape[-1])


def _angle(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    return torch.atan2(torch.linalg.norm(torch.cross(a, b, dim=-1), dim=-1), (a * b).sum(-1))


def point_pair_features(xyz, normals, idx) -> torch.Tensor:
    """Return PPF (B, N, K, 4): |d|, angle(n_i, d), angle(n_j, d), angle(n_i, n_j) for d = x_j - x_i."""
    nbr_xyz, nbr_n = _gather(xyz, idx), _gather(normals, idx)
    d = nbr_xyz - xyz.unsqueeze(2)
    n_i = normals.unsqueeze(2).expand_as(nbr_n)
    return torch.stack(
        [torch.linalg.norm(d, dim=-1), _angle(n_i, d), _angle(nbr_n, d), _angle(n_i, nbr_n)], dim=-1
    )


class FeatureExtractor(nn.Module):
    """Per-point features from [xyz, neighbour offsets, PPF] (10 channels per neighbour), max-pooled."""

    def __init__(self, config: RPMNetConfig):
        super().__init__()
        self.prepool = _mlp([10, *config.prepool], config.groups)
        self.postpool = _mlp([config.prepool[-1], *config.postpool, config.postpool[-1]], config.groups, True)

    def forward(self, xyz: torch.Tensor, idx: torch.Tensor, ppf: torch.Tensor) -> torch.Tensor:
        """xyz (B, N, 3) current positions, idx (B, N, K), ppf (B, N, K, 4) -> unit features (B, N, C)."""
        b, n, k = idx.shape
        offsets = _gather(xyz, idx) - xyz.unsqueeze(2)
        centre = xyz.unsqueeze(2).expand_as(offsets)
        x = torch.cat([centre, offsets, ppf], dim=-1).reshape(b, n * k, 10).transpose(1, 2)
        x = self.prepool(x).reshape(b, -1, n, k).max(dim=3).values
        x = self.postpool(x).transpose(1, 2)
        return x / (torch.linalg.norm(x, dim=-1, keepdim=True) + 1e-8)


class ParameterNet(nn.Module):
    """PointNet over both clouds (with a source/target flag) predicting (beta, alpha) > 0 per sample."""

    def __init__(self, config: RPMNetConfig):
        super().__init__()
        self.encoder = _mlp([4, *config.param_widths], config.groups)
        self.head = nn.Sequential(
            *[m for w0, w1 in zip((config.param_widths[-1], *config.param_head), config.param_head, strict=False)
              for m in (nn.Linear(w0, w1), nn.ReLU(inplace=True))],
            nn.Linear(config.param_head[-1], 2),
        )

    def forward(self, src: torch.Tensor, tgt: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """src (B, N, 3), tgt (B, M, 3) -> beta (B,), alpha (B,)."""
        flagged = torch.cat([nn.functional.pad(src, (0, 1), value=0.0), nn.functional.pad(tgt, (0, 1), value=1.0)], 1)
        raw = nn.functional.softplus(self.head(self.encoder(flagged.transpose(1, 2)).max(dim=2).values))
        return raw[:, 0], raw[:, 1]


def sinkhorn_with_slack(log_alpha: torch.Tensor, iters: int) -> torch.Tensor:
    """Row/column-normalise exp(log_alpha) (B, N, M) with a slack row and column (zero log-affinity).

    Alternately normalises the N real rows (over M + slack columns) and the M real columns (over N + slack
    rows); returns the (B, N, M) block. With gradients it runs in log space as published; without, the
    same iterations run as diagonal scaling (two matrix-vector products per iteration, float64), which is
    exact up to rounding and several times faster.
    """
    if not torch.is_grad_enabled():
        scaled = _sinkhorn_scaling(log_alpha, iters)
        if bool(torch.isfinite(scaled).all()):
            return scaled
    padded = nn.functional.pad(log_alpha, (0, 1, 0, 1), value=0.0)
    for _ in range(iters):
        rows = torch.logsumexp(padded[:, :-1, :], dim=2, keepdim=True)
        padded = torch.cat([padded[:, :-1, :] - rows, padded[:, -1:, :]], dim=1)
        cols = torch.logsumexp(padded[:, :, :-1], dim=1, keepdim=True)
        padded = torch.cat([padded[:, :, :-1] - cols, padded[:, :, -1:]], dim=2)
    return torch.exp(padded[:, :-1, :-1])


def _sinkhorn_scaling(log_alpha: torch.Tensor, iters: int) -> torch.Tensor:
    """The same iterations as diagonal scaling P = diag(u) exp(log_alpha) diag(v), stabilised per row.

    With K = exp(log_alpha - r) for the row maxima r (>= 0, the slack's log-affinity), folding exp(r)
    into u makes the slack column enter each row step as exp(-r) and the slack row (scale 1,
    affinity 1) each column step as 1.
    """
    log_alpha = log_alpha.double()
    shift = log_alpha.amax(dim=2, keepdim=True).clamp_min(0.0)
    kernel = torch.exp(log_alpha - shift)
    slack = torch.exp(-shift)
    v = torch.ones(log_alpha.shape[0], log_alpha.shape[2], 1, dtype=torch.float64)
    for _ in range(iters):
        u = 1.0 / (kernel @ v + slack)
        v = 1.0 / (kernel.transpose(1, 2) @ u + 1.0)
    return (u * kernel * v.transpose(1, 2)).float()


def weighted_rigid_transform(a: torch.Tensor, b: torch.Tensor, weights: torch.Tensor) -> torch.Tensor:
    """Weighted Kabsch: the (B, 3, 4) [R | t] minimising sum w_i |R a_i + t - b_i|^2; a, b (B, N, 3), w (B, N)."""
    w = weights / (weights.sum(dim=1, keepdim=True) + 1e-5)
    w = w.unsqueeze(-1)
    ca, cb = (a * w).sum(1, keepdim=True), (b * w).sum(1, keepdim=True)
    cov = ((a - ca) * w).transpose(1, 2) @ (b - cb)
    u, _, vh = torch.linalg.svd(cov)
    v = vh.transpose(1, 2)
    det = torch.det(v @ u.transpose(1, 2))
    fix = torch.ones_like(cov[:, 0])
    fix[:, 2] = torch.sign(det) + (det == 0).to(det.dtype)
    rotation = v @ torch.diag_embed(fix) @ u.transpose(1, 2)
    translation = cb.transpose(1, 2) - rotation @ ca.transpose(1, 2)
    return torch.cat([rotation, translation], dim=2)


def transform_points(transform: torch.Tensor, xyz: torch.Tensor) -> torch.Tensor:
    """Apply (B, 3, 4) transforms to (B, N, 3) points."""
    return xyz @ transform[:, :, :3].transpose(1, 2) + transform[:, :, 3].unsqueeze(1)


def transform_normals(transform: torch.Tensor, normals: torch.Tensor) -> torch.Tensor:
    """Rotate (B, N, 3) normals by the rotation part of (B, 3, 4) transforms."""
    return normals @ transform[:, :, :3].transpose(1, 2)


@dataclass(frozen=True)
class TargetCache:
    """What RPM-Net needs of a target, computed once: xyz (1|B, M, 3), features (1|B, M, C)."""

    xyz: torch.Tensor
    features: torch.Tensor


class RPMNet(nn.Module):
    """RPM-Net: iterative feature matching + Sinkhorn with slack + weighted SVD."""

    def __init__(self, config: RPMNetConfig | None = None):
        super().__init__()
        self.config = config or default_config()
        self.features = FeatureExtractor(self.config)
        self.params = ParameterNet(self.config)

    def encode_target(self, xyz: torch.Tensor, normals: torch.Tensor) -> TargetCache:
        """Features of target clouds xyz, normals (B, M, 3); reuse the result across iterations/hypotheses."""
        idx = knn_ball(xyz, self.config.radius, self.config.n_neighbours)
        ppf = point_pair_features(xyz, normals, idx)
        return TargetCache(xyz=xyz, features=self.features(xyz, idx, ppf))

    def forward(
        self,
        src_xyz: torch.Tensor,
        src_normals: torch.Tensor,
        target: TargetCache,
        n_iters: int,
        init: torch.Tensor | None = None,
    ) -> tuple[list[torch.Tensor], list[torch.Tensor]]:
        """Register sources to a cached target; -> per-iteration transforms (B, 3, 4) and assignments (B, N, M).

        src_xyz, src_normals: (B, N, 3), or (1, N, 3) shared by B hypotheses given as init (B, 3, 4) rigid
        starting transforms (rotated copies of one source). A target cache with batch 1 is shared by all
        B. Neighbourhoods and PPF of the source are computed once (invariant under rigid motion); the
        xyz/offset channels are re-extracted from the moved source each iteration, and each transform is
        re-estimated from the original source to its soft correspondences, as in the paper, so it
        includes `init`.
        """
        idx = knn_ball(src_xyz, self.config.radius, self.config.n_neighbours)
        ppf = point_pair_features(src_xyz, src_normals, idx)
        batch = max(src_xyz.shape[0], target.xyz.shape[0], 1 if init is None else init.shape[0])
        src_xyz = src_xyz.expand(batch, -1, -1)
        idx = idx.expand(batch, -1, -1)
        ppf = ppf.expand(batch, -1, -1, -1)
        tgt_xyz = target.xyz.expand(batch, -1, -1)
        tgt_feat = target.features.expand(batch, -1, -1)
        moved = src_xyz if init is None else transform_points(init, src_xyz)
        transforms, assignments = [], []
        for _ in range(n_iters):
            beta, alpha = self.params(moved, tgt_xyz)
            src_feat = self.features(moved, idx, ppf)
            dist = torch.cdist(src_feat, tgt_feat).square()
            log_alpha = -beta[:, None, None] * (dist - alpha[:, None, None])
            perm = sinkhorn_with_slack(log_alpha, self.config.sinkhorn_iters)
            weights = perm.sum(dim=2)
            matched = perm @ tgt_xyz / (weights.unsqueeze(-1) + 1e-5)
            transform = weighted_rigid_transform(src_xyz, matched, weights)
            moved = transform_points(transform.detach(), src_xyz)
            transforms.append(transform)
            assignments.append(perm)
        return transforms, assignments


def save_checkpoint(path: str, model: RPMNet, extra: dict | None = None) -> None:
    """Write the model weights and config (torch file) to `path`."""
    payload = {"config": asdict(model.config), "state_dict": model.state_dict(), "extra": extra or {}}
    torch.save(payload, path)


def load_model(path: str | None = None) -> RPMNet:
    """Load an RPM-Net from a checkpoint file (default: the shipped one); no network access."""
    path = path or shipped_checkpoint_path()
    if not os.path.exists(path):
        raise FileNotFoundError(
            f"RPM-Net checkpoint not found at {path!r}; train one with `python -m ptreg train-rpmnet`"
        )
    payload = torch.load(path, map_location="cpu", weights_only=False)
    config = payload["config"]
    config = RPMNetConfig(**{k: tuple(v) if isinstance(v, list) else v for k, v in config.items()})
    model = RPMNet(config)
    model.load_state_dict(payload.get("state_dict") or payload["model"])
    model.eval()
    return model


def shipped_checkpoint_path() -> str:
    """Path of the checkpoint shipped as package data."""
    return os.path.join(os.path.dirname(__file__), "checkpoints", "rpmnet.pt")


def shipped_checkpoint_info() -> dict:
    """The JSON record beside the shipped checkpoint (command, data config, training time)."""
    path = os.path.join(os.path.dirname(__file__), "checkpoints", "rpmnet.json")
    with open(path) as handle:
        return json.load(handle)

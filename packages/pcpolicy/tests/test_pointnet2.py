import numpy as np
import pytest
import torch
from torch import nn

from pcpolicy.config import cpu_network_config, paper_network_config
from pcpolicy.maps import ActorMap, CriticMap, observation_indices, observation_to_tensors
from pcpolicy.pointnet2 import (
    FeaturePropagation,
    SetAbstraction,
    ball_query,
    batched_gather,
    compute_sampling_indices,
    farthest_point_sample,
    interpolation_neighbours,
    normalise_points,
    sampling_index_shapes,
)
from pcpolicy.testing import PushBoxEnv


def _batch(n=3, seed=0):
    env = PushBoxEnv(seed=seed)
    obs = [env.reset(seed=seed + i)[0] for i in range(n)]
    return observation_to_tensors({k: np.stack([o[k] for o in obs]) for k in obs[0]})


def test_normalise_points_per_sample():
    points = torch.randn(2, 50, 3) * torch.tensor([1.0, 10.0]).view(2, 1, 1) + 5.0
    normalised = normalise_points(points)
    torch.testing.assert_close(normalised.mean(dim=1), torch.zeros(2, 3), atol=1e-5, rtol=0)
    torch.testing.assert_close(normalised.abs().amax(dim=(1, 2)), torch.ones(2))


def test_farthest_point_sample_spreads_and_is_deterministic():
    points = torch.rand(2, 200, 3)
    first = farthest_point_sample(points, 20)
    assert first.shape == (2, 20)
    assert all(len(set(row.tolist())) == 20 for row in first)
    torch.testing.assert_close(first, farthest_point_sample(points, 20))
    # Each new sample is the farthest from those before it: min pairwise distance beats random picks.
    chosen = batched_gather(points, first)
    random_pick = points[:, :20]
    spread = lambda p: torch.cdist(p, p).add(torch.eye(20) * 10).amin(dim=-1).mean()  # noqa: E731
    assert spread(chosen) > spread(random_pick)
    with pytest.raises(ValueError):
        farthest_point_sample(points, 201)


def test_ball_query_stays_within_radius():
    points = torch.rand(1, 300, 3)
    centres = points[:, :10]
    neighbours = ball_query(points, centres, radius=0.2, n_neighbours=16)
    assert neighbours.shape == (1, 10, 16)
    distance = (batched_gather(points, neighbours) - centres.unsqueeze(2)).norm(dim=-1)
    assert torch.all(distance <= 0.2 + 1e-6)


def test_interpolation_weights_sum_to_one():
    index, weight = interpolation_neighbours(torch.rand(2, 30, 3), torch.rand(2, 8, 3), k=3)
    assert index.shape == (2, 30, 3)
    torch.testing.assert_close(weight.sum(-1), torch.ones(2, 30))


@pytest.mark.parametrize("mlp", [(8,), (8, 6)])
def test_set_abstraction_matches_naive_concatenation(mlp):
    torch.manual_seed(0)
    layer = SetAbstraction(in_features=4, mlp=mlp, global_pool=False)
    points, features = torch.rand(2, 40, 3), torch.rand(2, 40, 4)
    centres = farthest_point_sample(points, 10)
    neighbours = ball_query(points, batched_gather(points, centres), 0.4, 5)
    _, fast = layer(points, features, centres, neighbours)
    centre_points = batched_gather(points, centres)
    grouped = torch.cat(
        [
            batched_gather(points, neighbours) - centre_points.unsqueeze(2),
            batched_gather(features, neighbours),
        ],
        dim=-1,
    )
    naive_layers = [layer.first, nn.ReLU()] + ([*layer.rest[1:], nn.ReLU()] if layer.rest is not None else [])
    naive = nn.Sequential(*naive_layers)(grouped).amax(dim=2)
    torch.testing.assert_close(fast, naive, atol=1e-5, rtol=1e-5)
    global_layer = SetAbstraction(in_features=4, mlp=mlp, global_pool=True)
    _, pooled = global_layer(points, features)
    inputs = torch.cat([points - points.mean(1, keepdim=True), features], dim=-1)
    global_naive = [global_layer.first, nn.ReLU()] + (
        [*global_layer.rest[1:], nn.ReLU()] if global_layer.rest is not None else []
    )
    torch.testing.assert_close(
        pooled, nn.Sequential(*global_naive)(inputs).amax(dim=1, keepdim=True), atol=1e-5, rtol=1e-5
    )


def test_feature_propagation_matches_gathered_interpolation():
    torch.manual_seed(0)
    layer = FeaturePropagation(coarse_features=5, skip_features=3, mlp=(7, 4))
    coarse, skip = torch.rand(2, 8, 5), torch.rand(2, 30, 3)
    index, weight = interpolation_neighbours(torch.rand(2, 30, 3), torch.rand(2, 8, 3), k=3)
    fast = layer(coarse, skip, index, weight)
    interpolated = (batched_gather(coarse, index) * weight.unsqueeze(-1)).sum(dim=2)
    first = interpolated @ layer.coarse_projection.weight.T + layer.skip_projection(skip)
    torch.testing.assert_close(fast, layer.mlp(first), atol=1e-5, rtol=1e-5)


@pytest.mark.parametrize("config", [cpu_network_config(), paper_network_config()], ids=["cpu", "paper"])
def test_index_shapes_match_computed_indices(config):
    obs = _batch(2)
    indices = observation_indices(obs, config)
    shapes = sampling_index_shapes(config.backbone, 800, 400)
    assert set(shapes) == set(indices)
    for name, (shape, _) in shapes.items():
        assert tuple(indices[name].shape[1:]) == shape, name


def test_stored_indices_give_identical_outputs():
    torch.manual_seed(0)
    network = cpu_network_config()
    obs = _batch(3)
    actor = ActorMap(network, n_legs=2)
    critic = CriticMap(network, n_legs=2)
    fresh = observation_indices(obs, network)
    # Round-trip through the replay buffer's storage dtypes (int16 indices, float32 weights).
    stored = {
        k: torch.as_tensor(v.numpy().astype(np.int16 if v.dtype == torch.long else np.float32))
        for k, v in fresh.items()
    }
    stored = {k: v.long() if v.dtype == torch.int16 else v for k, v in stored.items()}
    with torch.no_grad():
        motion_fresh = actor(obs, fresh)
        motion_stored = actor(obs, stored)
        recomputed = actor(obs, observation_indices(obs, network))
        torch.testing.assert_close(motion_fresh, motion_stored, rtol=0, atol=0)
        torch.testing.assert_close(motion_fresh, recomputed, rtol=0, atol=0)
        assert motion_fresh.shape == (3, 400, 2, 3)
        q1, q2 = critic(obs, stored, motion_stored)
        assert q1.shape == (3, 400, 2) and not torch.equal(q1, q2)


def test_backbone_target_subset_equals_full_map():
    torch.manual_seed(0)
    network = cpu_network_config()
    obs = _batch(2)
    critic = CriticMap(network, n_legs=1)
    indices = observation_indices(obs, network)
    with torch.no_grad():
        full = critic.point_features(obs, indices)
        targets = torch.tensor([[7, 123], [0, 399]])
        subset = critic.point_features(obs, indices, targets=targets)
    torch.testing.assert_close(
        subset, torch.stack([full[0, [7, 123]], full[1, [0, 399]]]), atol=1e-5, rtol=1e-5
    )


def test_indices_reject_bad_shapes():
    with pytest.raises(ValueError, match=r"\(B, N, 3\)"):
        compute_sampling_indices(torch.rand(10, 3), cpu_network_config().backbone, 5)


@pytest.mark.parametrize("global_pool", [False, True])
def test_single_layer_pooling_gradient_matches_autograd_of_max(global_pool):
    torch.manual_seed(0)
    layer = SetAbstraction(in_features=4, mlp=(8,), global_pool=global_pool)
    points, features = torch.rand(2, 40, 3), torch.rand(2, 40, 4, requires_grad=True)
    centres = farthest_point_sample(points, 10)
    neighbours = ball_query(points, batched_gather(points, centres), 0.4, 5)
    args = () if global_pool else (centres, neighbours)
    _, fast = layer(points, features, *args)
    (fast * torch.arange(fast.numel()).reshape(fast.shape)).sum().backward()
    fast_grads = [features.grad.clone(), layer.first.weight.grad.clone()]
    features.grad = None
    layer.zero_grad()
    inputs = torch.cat([points, features], dim=-1)
    if global_pool:
        grouped = inputs - torch.cat([points.mean(1, keepdim=True), torch.zeros(2, 1, 4)], dim=-1)
        naive = torch.relu(layer.first(grouped)).amax(dim=1, keepdim=True)
    else:
        centre = torch.cat([batched_gather(points, centres), torch.zeros(2, 10, 4)], dim=-1)
        naive = torch.relu(layer.first(batched_gather(inputs, neighbours) - centre.unsqueeze(2))).amax(dim=2)
    torch.testing.assert_close(fast, naive, atol=1e-5, rtol=1e-5)
    (naive * torch.arange(naive.numel()).reshape(naive.shape)).sum().backward()
    torch.testing.assert_close(fast_grads[0], features.grad, atol=1e-5, rtol=1e-5)
    torch.testing.assert_close(fast_grads[1], layer.first.weight.grad, atol=1e-4, rtol=1e-4)

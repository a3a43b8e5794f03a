"""Train RPM-Net on partial views generated here (resumable, progress bar, 1 thread by default).

Data: random_urdfs meshes 100-899 (never 000-099, legsim's set; 900-999 held out for validation and the
benchmark) and Open3D primitives, each rescaled to 5-15 cm, seen from a random egocentric viewpoint
(0.3-0.6 m, 20-70 deg elevation) with hidden-point removal, optional plane crops and depth noise, against
an independent full surface sample moved by a random rigid transform (uniform axis, angle up to
`max_angle_deg`, up to 20 cm). Inputs go through the same preprocessing as inference (`_rpm_input`).
Loss (paper): discounted L1 between source points moved by the estimated and true transforms over the
iterations, plus a small inlier term that keeps the soft assignment from collapsing onto the slack.
"""

from __future__ import annotations

import json
import os
import shutil
import sys
import time
from dataclasses import asdict, dataclass, replace

import numpy as np
import torch
from tqdm import tqdm

from ._rpm_input import RPMInputs, prepare_inputs
from .geometry import make_transform
from .metrics import rotation_error_deg
from .rpmnet import RPMNet, RPMNetConfig, save_checkpoint
from .shapes import HELDOUT_URDF_INDICES, PRIMITIVE_KINDS, Shape, primitive_shape, random_urdf_shape
from .views import make_case


@dataclass(frozen=True, kw_only=True)
class TrainConfig:
    """Training run settings (all recorded in the checkpoint's JSON)."""

    steps: int = 4000
    batch_size: int = 16
    lr: float = 1e-3
    lr_final_fraction: float = 0.05
    train_iters: int = 2
    eval_iters: int = 5
    inlier_weight: float = 0.01
    discount: float = 0.5
    max_angle_deg: float = 70.0
    task_fraction: float = 0.0  # share of pairs with the tasks' goal transforms (views.task_transform)
    urdf_first: int = 100
    urdf_last: int = 899
    n_primitives: int = 300
    primitive_fraction: float = 0.3
    shape_points: int = 2000
    size_range: tuple[float, float] = (0.6, 1.6)
    depth_noise_max: float = 0.003
    crop_probability: float = 0.5
    true_target_normal_fraction: float = 0.5
    n_view_points: int = 400
    n_target_points: int = 1000
    val_cases: int = 48
    val_every: int = 250
    save_every: int = 100
    seed: int = 0
    max_minutes: float = 75.0


def _scaled(shape: Shape, factor: float) -> Shape:
    return replace(shape, points=shape.points * factor)


class PairSampler:
    """Draws normalised (source, target, T_true) training pairs from the shape pool."""

    def __init__(self, config: TrainConfig, rng: np.random.Generator):
        self.config = config
        self.urdf, self.skipped = [], []
        for i in tqdm(range(config.urdf_first, config.urdf_last + 1), desc="loading random_urdfs", file=sys.stderr):
            try:
                self.urdf.append(random_urdf_shape(i, n_points=config.shape_points, seed=i))
            except ValueError:  # a broken mesh (e.g. 168 is all NaN): leave it out
                self.skipped.append(i)
        self.primitives = [
            primitive_shape(
                PRIMITIVE_KINDS[i % len(PRIMITIVE_KINDS)], np.random.default_rng(10_000 + i), config.shape_points
            )
            for i in range(config.n_primitives)
        ]

    def sample(self, rng: np.random.Generator, net: RPMNetConfig) -> tuple[RPMInputs, np.ndarray]:
        """Return inputs and the true (4, 4) transform between the normalised clouds."""
        c = self.config
        pool = self.primitives if rng.random() < c.primitive_fraction else self.urdf
        shape = _scaled(pool[rng.integers(len(pool))], rng.uniform(*c.size_range))
        relative = "task" if rng.random() < c.task_fraction else "bounded"
        while True:
            case = make_case(
                shape,
                rng,
                relative=relative,
                max_angle=np.radians(c.max_angle_deg),
                n_source=c.n_view_points,
                n_target=c.n_target_points,
                depth_noise=rng.uniform(0.0, c.depth_noise_max),
                crop_probability=c.crop_probability,
            )
            if len(case.source) >= 20:
                break
        inputs = prepare_inputs(
            case.source,
            case.target,
            n_source=net.n_source,
            n_target=net.n_target,
            target_normals=case.target_normals if rng.random() < c.true_target_normal_fraction else None,
            camera_position=case.camera_position,
            seed=int(rng.integers(2**31)),
        )
        return inputs, normalised_truth(inputs, case.T_target_source)


def normalised_truth(inputs: RPMInputs, T_target_source: np.ndarray) -> np.ndarray:
    """The true transform between normalised clouds: S_t T S_s^-1 with S(x) = scale (x - centre)."""
    rotation = T_target_source[:3, :3]
    t = inputs.scale * (rotation @ inputs.source_centre + T_target_source[:3, 3] - inputs.target_centre)
    return make_transform(rotation, t)


def _batch(items: list[tuple[RPMInputs, np.ndarray]]):
    def stack(name):
        return torch.from_numpy(np.stack([getattr(i, name) for i, _ in items]))

    truth = torch.from_numpy(np.stack([t[:3] for _, t in items]).astype(np.float32))
    return stack("source"), stack("source_normals"), stack("target"), stack("target_normals"), truth


def rpmnet_loss(model: RPMNet, batch, config: TrainConfig):
    """Return (loss, final-iteration mean L1) for one batch."""
    src, src_n, tgt, tgt_n, truth = batch
    cache = model.encode_target(tgt, tgt_n)
    transforms, perms = model(src, src_n, cache, n_iters=config.train_iters)
    target_points = src @ truth[:, :, :3].transpose(1, 2) + truth[:, :, 3].unsqueeze(1)
    loss = torch.zeros(())
    for i, (transform, perm) in enumerate(zip(transforms, perms, strict=True)):
        moved = src @ transform[:, :, :3].transpose(1, 2) + transform[:, :, 3].unsqueeze(1)
        weight = config.discount ** (len(transforms) - 1 - i)
        l1 = (moved - target_points).abs().mean()
        inlier = (1.0 - perm.sum(dim=2)).mean() + (1.0 - perm.sum(dim=1)).mean()
        loss = loss + weight * (l1 + config.inlier_weight * inlier)
    return loss, float(l1.detach())


def validation_set(config: TrainConfig, net: RPMNetConfig) -> list[tuple[RPMInputs, np.ndarray]]:
    """Fixed held-out cases (random_urdfs 900-999), same generator as training."""
    rng = np.random.default_rng(12345)
    items = []
    indices = list(HELDOUT_URDF_INDICES)
    for k in range(config.val_cases):
        shape = random_urdf_shape(indices[k % len(indices)], n_points=config.shape_points, seed=k)
        relative = "task" if k < round(config.task_fraction * config.val_cases) else "bounded"
        case = make_case(shape, rng, relative=relative, max_angle=np.radians(config.max_angle_deg),
                         n_source=config.n_view_points, n_target=config.n_target_points, depth_noise=0.001)
        inputs = prepare_inputs(case.source, case.target, n_source=net.n_source, n_target=net.n_target,
                                camera_position=case.camera_position, seed=k)
        items.append((inputs, normalised_truth(inputs, case.T_target_source)))
    return items


@torch.no_grad()
def validate(model: RPMNet, items, n_iters: int) -> dict:
    """Median/mean rotation error (deg) and the fraction under 10 deg on the validation set."""
    model.eval()
    src, src_n, tgt, tgt_n, truth = _batch(items)
    errors = []
    for start in range(0, len(items), 16):
        sl = slice(start, start + 16)
        cache = model.encode_target(tgt[sl], tgt_n[sl])
        transforms, _ = model(src[sl], src_n[sl], cache, n_iters=n_iters)
        for est, true in zip(transforms[-1].numpy(), truth[sl].numpy(), strict=True):
            errors.append(rotation_error_deg(est[:, :3], true[:, :3]))
    model.train()
    errors = np.asarray(errors)
    return {"rot_median_deg": float(np.median(errors)), "rot_mean_deg": float(errors.mean()),
            "under10": float((errors < 10).mean())}


def train(
    config: TrainConfig,
    net: RPMNetConfig,
    workdir: str,
    ship_dir: str | None = None,
    command: str = "",
    threads: int = 1,
    init_from: str | None = None,
) -> dict:
    """Train (or resume from workdir/last.pt) and return the final summary.

    init_from: an RPM-Net checkpoint whose weights start a new run (fine-tuning, e.g. to a wider rotation
    range); ignored when workdir already holds a run to resume.
    """
    torch.set_num_threads(threads)
    os.makedirs(workdir, exist_ok=True)
    state_path = os.path.join(workdir, "last.pt")
    model = RPMNet(net)
    optimiser = torch.optim.Adam(model.parameters(), lr=config.lr)
    schedule = torch.optim.lr_scheduler.LambdaLR(
        optimiser,
        lambda step: config.lr_final_fraction
        + (1 - config.lr_final_fraction) * 0.5 * (1 + np.cos(np.pi * min(step / config.steps, 1.0))),
    )
    rng = np.random.default_rng(config.seed)
    torch.manual_seed(config.seed)
    step, elapsed, history, commands = 0, 0.0, [], []
    if os.path.exists(state_path):
        state = torch.load(state_path, map_location="cpu", weights_only=False)
        model.load_state_dict(state["model"])
        optimiser.load_state_dict(state["optimiser"])
        schedule.load_state_dict(state["schedule"])
        rng.bit_generator.state = state["numpy_rng"]
        torch.set_rng_state(state["torch_rng"])
        step, elapsed, history = state["step"], state["elapsed_s"], state["history"]
        commands = state.get("commands", [])
        print(f"resumed from {state_path} at step {step} ({elapsed / 60:.1f} min trained)", file=sys.stderr)
    elif init_from is not None:
        payload = torch.load(init_from, map_location="cpu", weights_only=False)
        if payload["config"] != asdict(net):
            raise ValueError(f"--init-from {init_from!r} was trained with net config {payload['config']}, "
                             f"not {asdict(net)}")
        model.load_state_dict(payload["state_dict"])
        print(f"initialised from {init_from} (its step {payload.get('extra', {}).get('step')})", file=sys.stderr)
    commands = [*commands, {"from_step": step, "command": command}]  # every invocation that trained this run
    sampler = PairSampler(config, rng)
    val_items = validation_set(config, net)

    def save(final: bool = False):
        torch.save({"model": model.state_dict(), "optimiser": optimiser.state_dict(), "schedule": schedule.state_dict(),
                    "numpy_rng": rng.bit_generator.state, "torch_rng": torch.get_rng_state(), "step": step,
                    "elapsed_s": elapsed, "history": history, "config": asdict(config), "net": asdict(net),
                    "commands": commands},
                   state_path + ".tmp")
        os.replace(state_path + ".tmp", state_path)
        record = {
            "command": command,
            "commands": commands,
            "step": step,
            "steps_planned": config.steps,
            "training_minutes": round(elapsed / 60, 2),
            "finished": final,
            "machine": f"2-core CPU dev machine, torch threads={threads}, nice 10",
            "train_config": asdict(config),
            "init_from": init_from,
            "net_config": asdict(net),
            "data": {
                "random_urdfs_indices": f"{config.urdf_first:03d}-{config.urdf_last:03d} (000-099 reserved for legsim, "
                                        "never used; 900-999 held out)",
                "primitives": list(PRIMITIVE_KINDS),
                "validation": f"random_urdfs 900-999, {config.val_cases} cases",
            },
            "history": history[-20:],
        }
        save_checkpoint(os.path.join(workdir, "rpmnet.pt"), model, extra={"step": step})
        with open(os.path.join(workdir, "rpmnet.json"), "w") as handle:
            json.dump(record, handle, indent=1)
        if ship_dir:
            os.makedirs(ship_dir, exist_ok=True)
            shutil.copy(os.path.join(workdir, "rpmnet.pt"), os.path.join(ship_dir, "rpmnet.pt"))
            shutil.copy(os.path.join(workdir, "rpmnet.json"), os.path.join(ship_dir, "rpmnet.json"))

    model.train()
    bar = tqdm(total=config.steps, initial=step, desc="train-rpmnet", file=sys.stderr, mininterval=10)
    running = None
    budget_s = config.max_minutes * 60
    while step < config.steps and elapsed < budget_s:
        t0 = time.time()
        batch = _batch([sampler.sample(rng, net) for _ in range(config.batch_size)])
        loss, l1 = rpmnet_loss(model, batch, config)
        optimiser.zero_grad()
        loss.backward()
        torch.nn.utils.clip_grad_norm_(model.parameters(), 5.0)
        optimiser.step()
        schedule.step()
        step += 1
        elapsed += time.time() - t0
        running = l1 if running is None else 0.98 * running + 0.02 * l1
        bar.update(1)
        bar.set_postfix(l1=f"{running:.4f}", lr=f"{schedule.get_last_lr()[0]:.1e}", refresh=False)
        if step % config.val_every == 0 or step == config.steps:
            v0 = time.time()
            metrics = validate(model, val_items, config.eval_iters)
            elapsed += time.time() - v0
            history.append({"step": step, "minutes": round(elapsed / 60, 2), "train_l1": round(running, 5), **metrics})
            print(json.dumps(history[-1]), file=sys.stderr, flush=True)
        if step % config.save_every == 0:
            save()
    bar.close()
    final = step >= config.steps
    save(final=final)
    return {"step": step, "minutes": elapsed / 60, "finished": final, "history": history[-3:]}

"""train-rpmnet on a tiny budget: it checkpoints, resumes without loss, and fine-tunes from given weights."""

import dataclasses
import json

import pytest
import torch

from ptreg.rpmnet import RPMNetConfig, load_model
from ptreg.train import TrainConfig, train

TINY_NET = RPMNetConfig(prepool=(16, 16, 32), postpool=(32, 16), param_widths=(16, 32, 32), param_head=(16,),
                        groups=4, n_source=64, n_target=96)
TINY = TrainConfig(steps=3, batch_size=2, urdf_first=100, urdf_last=102, n_primitives=3, shape_points=300,
                   n_view_points=120, n_target_points=200, val_cases=2, val_every=2, save_every=1,
                   task_fraction=0.5, max_angle_deg=120.0)


def test_training_saves_resumes_and_records_every_command(tmp_path):
    work = tmp_path / "run"
    first = train(dataclasses.replace(TINY, steps=2), TINY_NET, str(work), command="first")
    assert first["step"] == 2
    state = torch.load(work / "last.pt", weights_only=False)
    before = {k: v.clone() for k, v in state["model"].items()}
    second = train(TINY, TINY_NET, str(work), ship_dir=str(tmp_path / "ship"), command="second")
    assert second["step"] == 3 and second["finished"]
    record = json.loads((tmp_path / "ship" / "rpmnet.json").read_text())
    assert [c["command"] for c in record["commands"]] == ["first", "second"]
    assert record["commands"][1]["from_step"] == 2 and record["train_config"]["task_fraction"] == 0.5
    assert [h["step"] for h in record["history"]] == [2, 3]
    after = torch.load(work / "last.pt", weights_only=False)["model"]
    assert any(not torch.equal(before[k], after[k]) for k in before)
    assert load_model(str(tmp_path / "ship" / "rpmnet.pt")).config == TINY_NET


def test_fine_tuning_starts_from_given_weights_and_refuses_other_networks(tmp_path):
    train(dataclasses.replace(TINY, steps=1), TINY_NET, str(tmp_path / "base"))
    summary = train(dataclasses.replace(TINY, steps=1, lr=1e-12), TINY_NET, str(tmp_path / "tuned"),
                    init_from=str(tmp_path / "base" / "rpmnet.pt"))
    assert summary["step"] == 1
    base = torch.load(tmp_path / "base" / "rpmnet.pt", weights_only=False)["state_dict"]
    tuned = torch.load(tmp_path / "tuned" / "rpmnet.pt", weights_only=False)["state_dict"]
    assert all(torch.allclose(base[k].float(), tuned[k].float(), atol=1e-6) for k in base)  # lr ~0: unchanged
    other = dataclasses.replace(TINY_NET, n_neighbours=8)
    with pytest.raises(ValueError, match="net config"):
        train(dataclasses.replace(TINY, steps=1), other, str(tmp_path / "other"),
              init_from=str(tmp_path / "base" / "rpmnet.pt"))

"""Writes the uniform average of several pcpolicy.Policy checkpoints of one run (actor and critic weights), as
stochastic weight averaging does with neighbouring checkpoints: python average_policies.py OUT.pt IN.pt...

The inputs must share their config and every tensor's shape (checkpoints of one training run)."""
import sys

import torch


def main(out: str, paths: list[str]) -> None:
    if len(paths) < 2:
        raise SystemExit("average_policies.py: give at least two checkpoints to average")
    loaded = [torch.load(p, map_location="cpu", weights_only=False) for p in paths]
    first = loaded[0]
    for path, other in zip(paths[1:], loaded[1:], strict=True):
        if other["config"] != first["config"] or other["n_critics"] != first["n_critics"]:
            raise SystemExit(f"{path}: its config differs from {paths[0]}'s; only checkpoints of one run average")
    averaged = dict(first)
    for net in ("actor", "critic"):
        averaged[net] = {}
        for key, tensor in first[net].items():
            stack = [d[net][key] for d in loaded]
            if any(t.shape != tensor.shape for t in stack):
                raise SystemExit(f"{net}.{key}: shapes differ between the checkpoints")
            averaged[net][key] = torch.stack([t.float() for t in stack]).mean(0).to(tensor.dtype)
    averaged["averaged_from"] = list(paths)
    torch.save(averaged, out)
    print(out)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2:])

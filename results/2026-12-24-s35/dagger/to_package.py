"""Writes the probes' label files (s34 lookahead.py's and dagger.py's .npz, object names from their .jsonl) in
`legmanip rerank collect`'s layout, for `legmanip rerank fit`: adds `object`, `motion_scale_m` (0.12 m, the
executor's default, which the bundled multi policy acts with) and `cand_next_options` (-1, unknown, where a file
did not record it).

  python to_package.py OUT_DIR PREFIX ...
"""

import json
import pathlib
import sys

import numpy as np

from legmanip.rerank import DATA_KEYS

out_dir, prefixes = pathlib.Path(sys.argv[1]), sys.argv[2:]
out_dir.mkdir(parents=True, exist_ok=True)
for prefix in prefixes:
    part = dict(np.load(prefix + ".npz"))
    lines = [json.loads(line) for line in open(prefix + ".jsonl")]
    names = [line["object"] for line in lines if len(line["candidates_flow_cm"]) > 1][:len(part["episode"])]
    if len(names) != len(part["episode"]):
        raise ValueError(f"{prefix}: {len(names)} labelled steps in the jsonl, {len(part['episode'])} in the npz")
    part["object"] = np.array(names)
    part.setdefault("cand_next_options", np.full(part["cand_valid"].shape, -1))
    part["motion_scale_m"] = np.float64(0.12)
    path = out_dir / (pathlib.Path(prefix).name + ".npz")
    np.savez_compressed(path, **{key: part[key] for key in (*DATA_KEYS, "motion_scale_m")})
    print(path, len(names), "states")

"""Sums screens by object: python compare.py NAME... (NAME: the prefix of the screen JSONs in this folder, e.g.
mpr_crouch_0001000); one row per name, the four screens (two tasks x seeds 0, 1) together."""
import glob
import json
import os
import sys
from collections import defaultdict


def compare(folder, names, suffix):
    """Prints, per name, the successes of the screens `{name}_multi-push-*{suffix}` in `folder`, summed by object."""
    for name in names:
        by, total, n, cells = defaultdict(lambda: [0, 0]), 0, 0, []
        for path in sorted(glob.glob(os.path.join(folder, f"{name}_multi-push-*{suffix}"))):
            d = json.load(open(path))
            wins = sum(e["success"] for e in d["per_episode"])
            cells.append(f"{d['task'].split('-')[-1]}/s{d['seed']} {wins} (unreachable {d['unreachable']}, "
                         f"falls {d['falls']})")
            total, n = total + wins, n + len(d["per_episode"])
            for e in d["per_episode"]:
                by[e["object"]][0] += e["success"]
                by[e["object"]][1] += 1
        print(f"{name}: {total}/{n}  [{', '.join(cells)}]")
        print("   ", {k: f"{v[0]}/{v[1]}" for k, v in sorted(by.items())})


if __name__ == "__main__":
    compare(os.path.dirname(os.path.abspath(__file__)), sys.argv[1:], "_seed*_proxy40.json")

"""Pairs two sets of eval JSONs episode by episode (the same seed gives the same episodes): wins in each, gained,
lost, McNemar's exact p. Usage: pair.py A.json B.json [A2.json B2.json ...] (A: reference, B: the change)."""
import json
import sys
from math import comb


def mcnemar(b: int, c: int) -> float:
    n = b + c
    if n == 0:
        return 1.0
    k = min(b, c)
    return min(1.0, 2 * sum(comb(n, i) for i in range(k + 1)) / 2**n)


files = sys.argv[1:]
total = [0, 0, 0, 0, 0]
for a_path, b_path in zip(files[::2], files[1::2], strict=True):
    a, b = (json.load(open(p))["per_episode"] for p in (a_path, b_path))
    assert len(a) == len(b)
    assert all(x["object"] == y["object"] for x, y in zip(a, b, strict=True)), "not the same episodes"
    wa, wb = sum(x["success"] for x in a), sum(y["success"] for y in b)
    gained = sum(not x["success"] and y["success"] for x, y in zip(a, b, strict=True))
    lost = sum(x["success"] and not y["success"] for x, y in zip(a, b, strict=True))
    for i, v in enumerate((len(a), wa, wb, gained, lost)):
        total[i] += v
    print(f"{b_path}: {wa} -> {wb} of {len(a)} (gained {gained}, lost {lost}, p = {mcnemar(gained, lost):.3f})")
if len(files) > 2:
    n, wa, wb, g, lo = total
    print(f"ALL: {wa} -> {wb} of {n} (gained {g}, lost {lo}, p = {mcnemar(g, lo):.3f})")

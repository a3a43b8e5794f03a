"""Pairs legmanip 0.1.43's default runs (evals/d43_*) with 0.1.42's on the same episodes
(results/2026-12-29-s41/default42/evals/d42_*): wins, the episodes each wins alone (A: 0.1.42, B: 0.1.43), McNemar's
p, walks, and whether every episode came out the same (as where the acting path did not change).

    python results/2026-12-30-s44/default43/pair.py
"""
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[2] / "tools"))
from summarise_screens import load, pooled_pairs  # noqa: E402

D42 = HERE.parents[1] / "2026-12-29-s41" / "default42" / "evals"
for b in sorted((HERE / "evals").glob("d43_*.json")):
    a = D42 / b.name.replace("d43_", "d42_")
    if not a.is_file():
        print(f"{b.name}: no 0.1.42 file {a.name}")
        continue
    first, second = load(a)["per_episode"], load(b)["per_episode"]
    same = all(e["success"] == f["success"] and e["steps"] == f["steps"]
               and abs(e["final_flow_m"] - f["final_flow_m"]) < 1e-9 for e, f in zip(first, second, strict=True))
    print(f"{b.stem[4:]} (recentre_m {load(b).get('recentre_m')}): {pooled_pairs([('wins', a, b)])}; every episode "
          f"the same: {same}")

"""Probe: where none of the policy's top 64 (point, leg) pairs is reachable, the candidates are the top pair alone,
which the controller refuses (an unreachable step, wasted). Does looking further down the whole score map for
reachable pairs (the same candidate rules over every pair) save those steps?

Usage: WIDEN=0|1 python widen_probe.py eval ARGS...   (legmanip eval's arguments; the ranker's path only)
Counts, on stderr as JSON at the end: the steps with no reachable pair in the top 64, and those where some pair
further down is reachable. WIDEN=1 acts on the widened candidates; WIDEN=0 only counts.
"""
import atexit
import json
import os
import sys

from legmanip import evaluate, lookahead, rerank

WIDEN = os.environ.get("WIDEN", "0") == "1"
ALL_PAIRS = 100_000  # more than any map has: every finite pair
counts = {"steps": 0, "none_reachable_in_top64": 0, "reachable_further_down": 0, "widen": WIDEN}
original = lookahead.lookahead_candidates


def widened(env, ranker, **kwargs):
    counts["steps"] += 1
    candidates = original(env, ranker, **kwargs)
    if len(candidates) > 1:
        return candidates
    counts["none_reachable_in_top64"] += 1
    wide = original(env, ranker, ranked=ALL_PAIRS, filter_ranks=ALL_PAIRS, **kwargs)
    if len(wide) > 1:
        counts["reachable_further_down"] += 1
        if WIDEN:
            return wide
    return candidates


rerank.lookahead_candidates = widened
atexit.register(lambda: print(json.dumps(counts), file=sys.stderr))

if __name__ == "__main__":
    if sys.argv[1:2] != ["eval"]:
        sys.exit("usage: widen_probe.py eval ARGS...")
    sys.exit(evaluate.main(sys.argv[2:]))

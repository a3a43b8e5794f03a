"""Probe: the tracker with turned priors (TURNS, default "45,90" degrees: the last estimate turned by each, both ways,
about the vertical, recentred; a turn costs its angle), to see whether they catch the multi-push objects' big turns.

Usage: TURNS=45,90 python turn_samples.py eval --task ... --pose-source tracking ...
"""

import os
import sys

from legmanip import perception

_init = perception.TrackingPose.__init__


def __init__(self, *args, **kwargs):
    turns = os.environ.get("TURNS", "45,90")
    kwargs.setdefault("turn_samples_deg", tuple(float(t) for t in turns.split(",") if t))
    _init(self, *args, **kwargs)


perception.TrackingPose.__init__ = __init__

if __name__ == "__main__":
    from legmanip.cli import main
    sys.exit(main(sys.argv[1:]))

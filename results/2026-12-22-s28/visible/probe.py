"""Probe: the tracker with ptreg.register_near's visible-chamfer fit measure (FIT=visible-chamfer|chamfer).

Usage: FIT=visible-chamfer python probe.py eval --task ... --pose-source tracking ...
"""

import os
import sys

from legmanip import perception

_init = perception.TrackingPose.__init__


def __init__(self, *args, **kwargs):
    kwargs.setdefault("fit", os.environ.get("FIT", "visible-chamfer"))
    _init(self, *args, **kwargs)


perception.TrackingPose.__init__ = __init__

if __name__ == "__main__":
    from legmanip.cli import main
    sys.exit(main(sys.argv[1:]))

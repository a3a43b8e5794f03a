"""Probe: the tracker with its flip expectation off (flip_bias_deg=0), to measure what the expectation adds.

Usage: python no_flip_bias.py eval --task box-flip-push ... --pose-source tracking ...
"""

import sys

from legmanip import perception

_init = perception.TrackingPose.__init__


def __init__(self, *args, **kwargs):
    kwargs.setdefault("flip_bias_deg", 0.0)
    _init(self, *args, **kwargs)


perception.TrackingPose.__init__ = __init__

if __name__ == "__main__":
    from legmanip.cli import main
    sys.exit(main(sys.argv[1:]))

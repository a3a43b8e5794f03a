"""The methods the paper compares: which legs each may use and which part of the action each learns."""

from __future__ import annotations

METHODS = ("ours", "ours-left-leg", "random-location", "flow", "planning")
#: Methods trained by `legmanip train` (planning is a hand-written baseline).
TRAINABLE_METHODS = ("ours", "ours-left-leg", "random-location", "flow")
#: Methods whose location comes from a critic-map ranking, which the reachability filter can walk down.
RANKED_METHODS = ("ours", "ours-left-leg", "flow")
#: Methods with a learned critic map and motion, which a map constraint (the tip shield, legmanip.tip_shield; the
#: reach mask, legmanip.reach_map) can constrain.
SHIELDED_METHODS = ("ours", "ours-left-leg")


def constraint_error(flag: str, method: str) -> str | None:
    """Returns why the map-constraint option `flag` (e.g. `--tip-shield`, `--reach-mask`) cannot act on `method`, or
    None where it can (the check of eval and train)."""
    if method in SHIELDED_METHODS:
        return None
    return f"{flag} constrains a learned critic map and motion ({', '.join(SHIELDED_METHODS)}), not {method}"


def tip_shield_error(method: str) -> str | None:
    """Returns why `--tip-shield` cannot act on `method`, or None where it can."""
    return constraint_error("--tip-shield", method)


def method_legs(method: str) -> tuple[str, ...]:
    """Returns the legs a method may use: leg selection for 'ours', the front-left leg otherwise (paper)."""
    return ("FL", "FR") if method == "ours" else ("FL",)

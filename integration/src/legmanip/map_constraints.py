"""A plug-in point for map constraints: `legmanip train|eval --map-constraint MODULE:FACTORY`.

A map constraint (pcpolicy.maps.MapConstraint) decides which (object point, leg) pairs a critic-map policy may
choose and may change the motions it scores; HybridTD3 applies it in the rollout, the TD target and the actor loss,
and a Policy applies it when it acts. legmanip ships two (the tip shield, the reach mask) behind their own flags.
Any other, from any importable module, plugs in here: `--map-constraint MODULE:FACTORY` calls FACTORY with the
keyword settings of `--map-constraint-set NAME=VALUE` (each VALUE read as a Python literal where it is one, else
kept as text) and uses what it returns. It is applied first, before the tip shield and the reach mask
(pcpolicy.chain_map_constraints). Eval JSON and train_config.json record the spec and settings, and the
constraint's `settings()` and `stats()` where it has them.

`legmanip.push_line:PushLineConstraint` is one such constraint, shipped as a working example.
"""

from __future__ import annotations

import argparse
import ast
import copy
import importlib

import numpy as np

import pcpolicy
from legmanip.methods import constraint_error
from pcpolicy.policy import as_observation


def parse_constraint_settings(items: list[str] | None) -> dict:
    """Returns {name: value} from command-line items 'NAME=VALUE' (VALUE a Python literal where it parses as one,
    else the text); ValueError naming the item for one without '=' or a repeated or non-identifier name."""
    settings = {}
    for item in items or ():
        name, sep, text = item.partition("=")
        if not sep or not name.isidentifier():
            raise ValueError(f"map-constraint setting {item!r} must be NAME=VALUE with NAME a Python identifier")
        if name in settings:
            raise ValueError(f"map-constraint setting {name!r} is given twice")
        try:
            settings[name] = ast.literal_eval(text)
        except (ValueError, SyntaxError):
            settings[name] = text
    return settings


def load_map_constraint(spec: str, settings: dict | None = None):
    """Returns the map constraint FACTORY(**settings) of `spec` 'MODULE:FACTORY' (FACTORY a dotted attribute path
    inside MODULE). Raises ValueError for a malformed spec, ImportError for a module that does not import,
    AttributeError for a missing factory, TypeError for a factory that is not callable, refuses the settings, or
    returns something that is not callable."""
    module_name, sep, attribute = spec.partition(":")
    if not sep or not module_name or not attribute:
        raise ValueError(f"map constraint {spec!r} must be MODULE:FACTORY, e.g. legmanip.push_line:PushLineConstraint")
    try:
        target = importlib.import_module(module_name)
    except ImportError as error:
        raise ImportError(f"map constraint {spec!r}: module {module_name!r} does not import ({error})") from error
    for part in attribute.split("."):
        if not hasattr(target, part):
            raise AttributeError(f"map constraint {spec!r}: {module_name} has no {attribute!r}")
        target = getattr(target, part)
    if not callable(target):
        raise TypeError(f"map constraint {spec!r}: {attribute} is not callable")
    try:
        constraint = target(**(settings or {}))
    except TypeError as error:
        raise TypeError(f"map constraint {spec!r} refused its settings {settings or {}}: {error}") from error
    if not callable(constraint):
        raise TypeError(f"map constraint {spec!r} returned a {type(constraint).__name__}, which is not callable "
                        "as (observations, motion) -> (motion, allowed)")
    return constraint


def constraint_record(spec: str, settings: dict, constraint, *, with_stats: bool = True) -> dict:
    """Returns how eval JSON and train_config.json record a plugged-in constraint: its spec and command-line
    settings, and its own `settings()` and (with `with_stats`) `stats()` where it has them."""
    record = {"spec": spec, "settings": settings}
    for name in ("settings", "stats") if with_stats else ("settings",):
        method = getattr(constraint, name, None)
        if callable(method):
            record[f"constraint_{name}"] = method()
    return record


def add_constraint_arguments(parser: argparse.ArgumentParser, what: str) -> None:
    """Adds `--map-constraint MODULE:FACTORY` (its help starting with `what` the constraint does there) and
    `--map-constraint-set NAME=VALUE` to a command's parser (train and eval share them)."""
    parser.add_argument("--map-constraint", default=None, metavar="MODULE:FACTORY",
                        help=f"ours/ours-left-leg: {what} (FACTORY(**settings) returns a pcpolicy map constraint; "
                             "applied before the tip shield and the reach mask where either is on, a bundled "
                             "policy's acts_with shield included; legmanip.map_constraints), e.g. "
                             "legmanip.push_line:PushLineConstraint; recorded with the run")
    parser.add_argument("--map-constraint-set", action="append", default=None, metavar="NAME=VALUE",
                        help="a keyword setting of --map-constraint's factory (repeatable; VALUE a Python literal)")


def plugged_in_constraint(parser: argparse.ArgumentParser, args) -> tuple[object | None, dict]:
    """Returns the map constraint of `--map-constraint` and `--map-constraint-set` (None and {} without one), or
    exits through `parser.error` naming what is wrong with them (train and eval share it)."""
    if args.map_constraint is None:
        if args.map_constraint_set:
            parser.error("--map-constraint-set sets the factory of --map-constraint; it needs --map-constraint")
        return None, {}
    if constraint_error("--map-constraint", args.method):
        parser.error(constraint_error("--map-constraint", args.method))
    try:
        settings = parse_constraint_settings(args.map_constraint_set)
        return load_map_constraint(args.map_constraint, settings), settings
    except (ValueError, TypeError, ImportError, AttributeError) as error:
        parser.error(str(error))



class ConstrainedPolicy(pcpolicy.PointCloudPolicy):
    """A critic-map policy acting under a map constraint: it ranks only the pairs the constraint allows, with the
    constraint's motions.

    policy: a pcpolicy.Policy whose location is the critic's (not the random-location baseline); constraint: a
    pcpolicy.maps.MapConstraint. The networks are shared; only a copy of the policy acts under the constraint.
    """

    def __init__(self, policy, constraint):
        if not isinstance(policy, pcpolicy.Policy) or policy.config.location_policy == "random":
            raise TypeError(f"{type(self).__name__} needs a critic-map pcpolicy.Policy, got {type(policy).__name__}")
        if not callable(constraint):
            raise TypeError(f"a map constraint must be callable, got {type(constraint).__name__}")
        self.constraint = constraint
        self.policy = copy.copy(policy)
        self.policy.map_constraint = constraint
        self.legs = policy.legs

    def scored_maps(self, observation: pcpolicy.Observation) -> tuple[np.ndarray, np.ndarray]:
        """Returns scores (N_o, L), -inf where the constraint rules a pair out, and its motions (N_o, L, 3)."""
        scores, motions = self.policy.maps(as_observation(observation))
        return scores.astype(np.float64), motions

    def act(self, observation) -> pcpolicy.Action:
        """The critic's best (point, leg) among the pairs the constraint allows, and its motion."""
        return pcpolicy.greedy_action(*self.scored_maps(observation), self.legs)

"""Helpers shared by the root tests: where the five distributions live and what they declare."""

from __future__ import annotations

import ast
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
COMPONENTS = ("legsim", "legctl", "ptreg", "pcpolicy")
DISTRIBUTIONS = {name: ROOT / "packages" / name for name in COMPONENTS} | {"legmanip": ROOT / "integration"}


def pyproject(dist: str) -> dict:
    """Returns the parsed pyproject.toml of a distribution."""
    return tomllib.loads((DISTRIBUTIONS[dist] / "pyproject.toml").read_text())


def declared_version(dist: str) -> str:
    """Returns `__version__` from src/<dist>/__init__.py, read statically (the single source of truth)."""
    init = DISTRIBUTIONS[dist] / "src" / dist / "__init__.py"
    for node in ast.parse(init.read_text()).body:
        if isinstance(node, ast.Assign) and any(getattr(t, "id", None) == "__version__" for t in node.targets):
            return ast.literal_eval(node.value)
    raise AssertionError(f"{init} defines no __version__")


def imported_top_level_modules(path: Path) -> set[str]:
    """Returns the top-level module names a Python file imports (absolute imports only)."""
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            names.update(alias.name.split(".")[0] for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.add(node.module.split(".")[0])
    return names

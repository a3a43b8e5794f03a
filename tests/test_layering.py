"""The four component packages never import each other; only legmanip composes them."""

from __future__ import annotations

import pytest

from tests._repo import COMPONENTS, DISTRIBUTIONS, imported_top_level_modules

FORBIDDEN = set(COMPONENTS) | {"legmanip"}


@pytest.mark.parametrize("component", COMPONENTS)
def test_component_imports_no_sibling(component):
    offenders = []
    for folder in ("src", "tests"):
        for path in sorted((DISTRIBUTIONS[component] / folder).rglob("*.py")):
            siblings = imported_top_level_modules(path) & (FORBIDDEN - {component})
            if siblings:
                offenders.append(f"{path.relative_to(DISTRIBUTIONS[component])} imports {sorted(siblings)}")
    assert not offenders, f"{component} must not import its siblings:\n" + "\n".join(offenders)


def test_layering_check_catches_a_sibling_import(tmp_path):
    bad = tmp_path / "bad.py"
    bad.write_text("import numpy\nfrom legsim.robot import GO1\n")
    assert imported_top_level_modules(bad) & FORBIDDEN == {"legsim"}

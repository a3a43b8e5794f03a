"""Each distribution has one version source, and legmanip's ranges admit its siblings' versions."""

from __future__ import annotations

import importlib

import pytest
from packaging.requirements import Requirement
from packaging.version import Version

from tests._repo import COMPONENTS, DISTRIBUTIONS, declared_version, pyproject


@pytest.mark.parametrize("dist", sorted(DISTRIBUTIONS))
def test_version_has_one_source(dist):
    project = pyproject(dist)["project"]
    assert "version" not in project, f"{dist}: version must come from __version__, not pyproject"
    assert "version" in project["dynamic"]
    assert pyproject(dist)["tool"]["setuptools"]["dynamic"]["version"] == {"attr": f"{dist}.__version__"}
    Version(declared_version(dist))  # parses as PEP 440


@pytest.mark.parametrize("dist", sorted(DISTRIBUTIONS))
def test_installed_version_matches_source(dist):
    module = importlib.import_module(dist)
    assert module.__version__ == declared_version(dist)


def test_legmanip_ranges_admit_sibling_versions():
    requirements = {Requirement(r).name: Requirement(r) for r in pyproject("legmanip")["project"]["dependencies"]}
    for component in COMPONENTS:
        assert component in requirements, f"legmanip does not declare {component}"
        spec = requirements[component].specifier
        assert str(spec), f"legmanip's requirement on {component} has no version range"
        version = declared_version(component)
        assert spec.contains(version), f"legmanip requires {component}{spec} but the package is {version}"


@pytest.mark.parametrize("component", COMPONENTS)
def test_components_do_not_depend_on_siblings(component):
    names = {Requirement(r).name for r in pyproject(component)["project"]["dependencies"]}
    assert not names & (set(COMPONENTS) | {"legmanip"}), f"{component} declares a sibling dependency"


def test_torch_is_never_unpinned_in_setup():
    makefile = (DISTRIBUTIONS["legmanip"].parent / "Makefile").read_text()
    assert "torch==2.13.0" in makefile

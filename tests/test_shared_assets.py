"""Files that cross package boundaries stay identical to their one source."""

from __future__ import annotations

from tests._repo import DISTRIBUTIONS

LEGSIM_URDF = DISTRIBUTIONS["legsim"] / "src" / "legsim" / "assets" / "go1.urdf"
LEGCTL_TEST_URDF = DISTRIBUTIONS["legctl"] / "tests" / "data" / "go1.urdf"


def test_legctl_test_urdf_is_legsims_go1():
    # legctl's own tests cannot import legsim, so they keep a copy of the URDF; it must not drift.
    assert LEGCTL_TEST_URDF.exists(), f"{LEGCTL_TEST_URDF} is missing"
    assert LEGCTL_TEST_URDF.read_text() == LEGSIM_URDF.read_text(), (
        f"{LEGCTL_TEST_URDF} differs from {LEGSIM_URDF}; copy it again")


def test_readme_names_the_two_commands_and_makefile_has_them():
    readme = (DISTRIBUTIONS["legmanip"].parent / "README.md").read_text()
    makefile = (DISTRIBUTIONS["legmanip"].parent / "Makefile").read_text()
    for command in ("make demo", "make test"):
        assert command in readme
    for target in ("setup:", "test:", "test-slow:", "demo:"):
        assert target in makefile

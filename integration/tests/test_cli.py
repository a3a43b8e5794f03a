"""Every `legmanip` subcommand resolves to a module with a main(argv)."""

from __future__ import annotations

import importlib

import pytest

from legmanip import cli


@pytest.mark.parametrize("command", sorted(cli.SUBCOMMANDS))
def test_subcommand_modules_have_main(command):
    module = importlib.import_module(cli.SUBCOMMANDS[command][0])
    assert callable(module.main)


def test_help_and_unknown_command(capsys):
    assert cli.main(["--help"]) == 0
    assert "demo" in capsys.readouterr().out
    with pytest.raises(SystemExit):
        cli.main(["fly"])

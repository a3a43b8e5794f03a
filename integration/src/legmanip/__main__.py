"""`python -m legmanip COMMAND ...`, the same as the `legmanip` command (e.g. `python -m legmanip bench --json`)."""

import sys

from legmanip.cli import main

sys.exit(main())

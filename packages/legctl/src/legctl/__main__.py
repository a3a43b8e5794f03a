"""`python -m legctl bench --json`."""

import sys

from .bench import main

sys.exit(main())

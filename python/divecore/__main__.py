"""`python -m divecore COMMAND ...`: the command line of `divecore.cli`."""

import sys

from .cli import main

sys.exit(main())

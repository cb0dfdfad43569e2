"""``python -m softgrip``: the ``softgrip`` command line (softgrip.cli)."""

import sys

from .cli import main

sys.exit(main())

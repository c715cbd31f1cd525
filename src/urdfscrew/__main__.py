"""``python -m urdfscrew``: the same as the ``urdfscrew`` command."""

import sys

from .cli.main import main

sys.exit(main())

"""``python -m seislvl.cli``: the ``seislvl`` command line."""

from __future__ import annotations

import sys

from seislvl.cli.app import main

sys.exit(main())

"""``python -m agents``: the installed ``rotor-env`` command (library commands plus the main job ``run``)."""

import sys

from .cli import main

sys.exit(main())

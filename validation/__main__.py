"""``python -m validation``: regenerate docs/validation.md (validation.runner)."""

import sys

from .runner import main

sys.exit(main())

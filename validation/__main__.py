"""``python -m validation``: regenerate docs/validation.md."""

import sys

from .cases import main

sys.exit(main())

"""``python -m toolkit`` is ``cftc``."""

import sys

from .cli import main

sys.exit(main())

"""``python -m toolkit`` is ``cftc``."""

import sys

try:
    from toolkit.cli import main
except KeyboardInterrupt:  # Ctrl-C while the toolkit is imported: nothing has started, nothing was written
    print("cftc: interrupted while starting: nothing was written", file=sys.stderr)
    sys.exit(130)

sys.exit(main())

"""``python -m pipescan``: the same as the ``pipescan`` command."""

import sys

try:
    from pipescan.cli import main
except KeyboardInterrupt:  # Ctrl-C while the command line is still loading
    sys.stderr.write("pipescan: interrupted\n")
    raise SystemExit(130) from None

raise SystemExit(main())

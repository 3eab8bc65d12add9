"""``python -m pipescan``: the same as the ``pipescan`` command."""

import sys

try:
    from pipescan.cli import entry
except KeyboardInterrupt:  # Ctrl-C while the command line is still loading
    sys.stderr.write("pipescan: interrupted\n")
    raise SystemExit(130) from None

entry()

"""``python -m pipescan``: the same as the ``pipescan`` command."""

from pipescan.cli import main

raise SystemExit(main())

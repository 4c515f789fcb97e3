"""``quadgait-train`` from a checkout: `agents.cli.train_main` (see ``--help``)."""

from __future__ import annotations

import sys

from agents.cli import train_main

if __name__ == "__main__":
    sys.exit(train_main())

"""``quadgait-evaluate`` from a checkout: `agents.cli.evaluate_main` (see ``--help``)."""

from __future__ import annotations

import sys

from agents.cli import evaluate_main

if __name__ == "__main__":
    sys.exit(evaluate_main())

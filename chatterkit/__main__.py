"""``python -m chatterkit``: the command line (:mod:`chatterkit.app.cli`)."""

import sys

from chatterkit.app.cli import main

sys.exit(main())

"""``python -m analysis.cli``: the same as the ``samplab`` console script."""

import sys

from . import main

sys.exit(main())

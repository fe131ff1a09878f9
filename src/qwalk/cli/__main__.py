"""``python -m qwalk.cli``: the same as the ``qwalk`` command."""

import sys

from qwalk.cli.main import main

sys.exit(main())

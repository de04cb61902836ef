"""``python -m fault_tolerant_design.cli``."""

import sys

from . import main

sys.exit(main())

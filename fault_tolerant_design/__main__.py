"""``python -m fault_tolerant_design`` runs the ``ftd`` command line."""

import sys

from .cli import main

sys.exit(main())

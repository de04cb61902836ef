"""``python -m fault_tolerant_design`` runs the ``ftd`` command line."""

import sys

from fault_tolerant_design.cli import main

sys.exit(main())

"""``python -m tools.handouts``: build the PDF handouts (see :mod:`tools.handouts.build`)."""

import sys

from .build import main

sys.exit(main())

"""``python -m fosusp_fmu.cli``: the ``fosusp`` command line."""
import sys

from fosusp_fmu.cli import main

sys.exit(main())

"""`python3 workflows/scripts/cwflow plan [--configfile FILE]`: the study's plan (plan.py)."""

import os
import sys

if __package__ in (None, ""):  # run as a directory: its parent holds cwflow and wallgrammar
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from cwflow.plan import main  # noqa: E402

sys.exit(main())

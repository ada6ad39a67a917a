"""`/usr/bin/python3 workflows/scripts/cwflow.py plan [--configfile FILE]`: the study's plan, as
chutewave_workflow.cwflow.plan prints it."""

import os
import sys

# chutewave_workflow is in workflows/, beside this folder of entry points, which is itself taken off
# the import path: none of its file names may shadow an installed module (issue 34).
_HERE = os.path.dirname(os.path.abspath(__file__))
sys.path[:] = [os.path.dirname(_HERE)] + [p for p in sys.path if os.path.abspath(p or os.curdir) != _HERE]

from chutewave_workflow.cwflow.plan import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())

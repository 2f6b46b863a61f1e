"""cleft: will this lobed superpressure balloon deploy, or can it stay clefted?"""

from ._cleft import __version__

# Pure-Python parts (need no solver). `cleft.sweep` is the function; its helpers live in the
# module `cleft.sweep` (import them with `from cleft.sweep import apply_overrides`).
from . import analysis, plot
from .errors import CleftError, DivergedError, InputError, InterruptedRun
from .runs import STATE_NAMES, Run, read_run
from .simulate import CleftTestResult, InflateResult, ShearResult, cleft_test, inflate, shear
from .sweep import sweep

__all__ = ["__version__"]
__all__ += ["analysis", "plot", "sweep", "read_run", "Run", "STATE_NAMES"]
__all__ += ["CleftError", "InputError", "DivergedError", "InterruptedRun"]
__all__ += ["shear", "ShearResult", "inflate", "InflateResult", "cleft_test", "CleftTestResult"]

"""Type stubs of the native module ``cleft._cleft`` (built by maturin from crates/py).

Keep in step with crates/py/src/lib.rs: every function the module adds gets its signature here.
The native layer raises the exceptions of :mod:`cleft.errors` (``InputError`` for bad input,
``DivergedError``, ``InterruptedRun``; ``KeyboardInterrupt`` on Ctrl-C).
"""

from typing import Any, Callable, Dict, Mapping, Optional, Union

#: The crate version (``CARGO_PKG_VERSION`` of cleft-py), e.g. ``"0.1.0"``.
__version__: str

# --- procedures (crates/py/src/shear.rs, inflate.rs); the typed wrappers are cleft.simulate ---

_Progress = Optional[Callable[[Dict[str, Any]], Any]]

def shear(
    material: str,
    test: Optional[str],
    increments: int,
    method: str,
    triangles: int,
    out: Optional[str],
    progress: _Progress,
    tests_file: Optional[str],
    superposition: str,
) -> Dict[str, Any]:
    """The shear test; returns the fields of :class:`cleft.ShearResult` (``summary``, the
    arrays, ``history``, ``segments``, ``corners``, ``files`` as str, ``progress_calls``)."""
    ...

def inflate(
    design: Union[str, Mapping[str, Any]],
    resolution: str,
    symmetry: str,
    dp_bottom: Optional[float],
    gradient: Optional[float],
    gravity: Optional[float],
    hold: int,
    pattern: Optional[str],
    relaxation: str,
    contact: bool,
    out: Optional[str],
    progress: _Progress,
) -> Dict[str, Any]:
    """The symmetric inflation; returns the fields of :class:`cleft.InflateResult` plus
    ``converged``."""
    ...

def cleft_test(
    design: Union[str, Mapping[str, Any]],
    resolution: str,
    method: str,
    dp_bottom: Optional[float],
    gradient: Optional[float],
    gravity: Optional[float],
    start: str,
    pattern: Optional[str],
    raise_to: Optional[float],
    contact: bool,
    top_fitting: str,
    relaxation: str,
    out: Optional[str],
    progress: _Progress,
) -> Dict[str, Any]:
    """The clefting test; returns the fields of :class:`cleft.CleftTestResult` plus
    ``converged``."""
    ...

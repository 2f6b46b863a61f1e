"""Type stubs of the native module ``cleft._cleft`` (built by maturin from crates/py).

Keep in step with crates/py/src/lib.rs: every function the module adds gets its signature here.
The native layer raises the exceptions of :mod:`cleft.errors` (``InputError`` for bad input,
``DivergedError``, ``InterruptedRun``; ``KeyboardInterrupt`` on Ctrl-C).
"""

#: The crate version (``CARGO_PKG_VERSION`` of cleft-py), e.g. ``"0.1.0"``.
__version__: str

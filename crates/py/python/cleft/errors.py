"""The exception hierarchy of cleft.

Every error that cleft raises on purpose derives from :class:`CleftError`, so ``except
cleft.CleftError`` catches all of them and nothing else. The native module ``cleft._cleft``
maps the Rust error enums onto these classes (the py crate only converts; it defines no
exceptions of its own), and the pure-Python modules (``cleft.analysis``, ``cleft.runs``,
``cleft.sweep``) raise them too.

=====================  =======================================================================
class                  raised when
=====================  =======================================================================
``CleftError``         base class; never raised directly
``InputError``         a design, scenario, run file or argument is invalid. The message names
                       the file (if any) and the field, and says how to fix it. Also a
                       ``ValueError`` so that generic code that catches ``ValueError`` keeps
                       working (the CLI exits with code 2 for the same errors).
``DivergedError``      the solver produced non-finite positions or exceeded its step budget
                       without reaching equilibrium; the message gives the step and the
                       offending node/element index.
``InterruptedRun``     a run was stopped before it finished (the native layer raises
                       ``KeyboardInterrupt`` for Ctrl-C itself; ``InterruptedRun`` is for a run
                       stopped by a callback or found incomplete when read back). The MCAP
                       file written so far is valid and finalised; its path is in ``.path``.
=====================  =======================================================================
"""

from __future__ import annotations

from typing import Optional

__all__ = ["CleftError", "InputError", "DivergedError", "InterruptedRun"]


class CleftError(Exception):
    """Base class of every error cleft raises on purpose."""


class InputError(CleftError, ValueError):
    """Invalid user input: a design, scenario, run file or argument.

    ``path`` is the file the bad value came from (``None`` for in-memory input) and ``field`` the
    dotted name of the offending field (``None`` if the whole input is at fault). Both also appear
    in the message.
    """

    def __init__(self, message: str, *, path: Optional[str] = None, field: Optional[str] = None):
        prefix = ""
        if path is not None:
            prefix += f"{path}: "
        if field is not None:
            prefix += f"field `{field}`: "
        super().__init__(prefix + message)
        self.path = path
        self.field = field


class DivergedError(CleftError):
    """The solver diverged (non-finite state or no equilibrium within the step budget)."""


class InterruptedRun(CleftError):
    """A run stopped before it finished; the file written so far (``path``) is valid."""

    def __init__(self, message: str, *, path: Optional[str] = None):
        super().__init__(message if path is None else f"{path}: {message}")
        self.path = path

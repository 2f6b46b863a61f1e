"""Material laws of cleft, evaluated over numpy arrays (PHYSICS.md §4–5).

Strains are rows ``(E11, E22, gamma12)`` in the film's material axes (axis 1 = machine direction
= meridian), Green–Lagrange with engineering shear ``gamma12 = 2·E12``; stresses are rows
``(S11, S22, S12)`` (2nd Piola–Kirchhoff) in **Pa**. Each film function returns three arrays:

- ``stresses``: shape (n, 3), float64, Pa;
- ``states``: shape (n,), int8: :data:`TAUT` (0), :data:`WRINKLED` (1), :data:`SLACK` (2);
- ``angles``: shape (n,), rad in [0, π): the wrinkle (tension) direction from axis 1 when
  wrinkled, the major principal stress direction when taut, 0 when slack.

The wrinkling ``criterion`` is ``"mixed"`` (default), ``"stress"`` or ``"strain"``
(PHYSICS.md §4.2). Bad arguments raise :class:`cleft.errors.InputError` (a ``ValueError``).
All the physics is in the Rust crate ``cleft-materials``; this module only converts.
"""

from __future__ import annotations

from typing import Any, Dict, Sequence, Tuple

import numpy as np

from ._cleft import materials as _native

__all__ = [
    "TAUT",
    "WRINKLED",
    "SLACK",
    "isotropic",
    "miller_hedgepeth",
    "kang_im",
    "sf420",
    "cable",
    "sf420_pseudoelastic",
]

#: State code of a film in biaxial tension.
TAUT = 0
#: State code of a wrinkled film (uniaxial tension along the wrinkles).
WRINKLED = 1
#: State code of a slack film (no stress).
SLACK = 2

Result = Tuple[np.ndarray, np.ndarray, np.ndarray]


def _strains(strains: Any) -> np.ndarray:
    a = np.ascontiguousarray(strains, dtype=np.float64)
    if a.ndim == 1 and a.shape[0] == 3:
        a = a.reshape(1, 3)
    return a


def isotropic(strains: Any, young: float, poisson: float, criterion: str = "mixed") -> Result:
    """Isotropic plane stress (taut), Miller–Hedgepeth when wrinkled, zero when slack.

    ``young`` in Pa. Taut: ``S = E/(1−ν²)·[[1, ν, 0], [ν, 1, 0], [0, 0, (1−ν)/2]]·E``;
    wrinkled: the uniaxial stress ``E·ε1`` along the major principal strain.
    """
    return _native.isotropic(_strains(strains), float(young), float(poisson), criterion)


def miller_hedgepeth(strains: Any, young: float, poisson: float) -> Result:
    """The isotropic film with the mixed criterion (the Miller–Hedgepeth law of PHYSICS.md §4.3).

    Same as :func:`isotropic` with ``criterion="mixed"``; named for readability of tests and
    notebooks that look at wrinkled states.
    """
    return isotropic(strains, young, poisson, "mixed")


def kang_im(
    strains: Any, c11: float, c12: float, c22: float, c66: float, criterion: str = "mixed"
) -> Result:
    """Orthotropic film ``Ĉ = [[c11, c12, 0], [c12, c22, 0], [0, 0, c66]]`` (Pa), Kang–Im
    wrinkle-angle search when wrinkled (PHYSICS.md §4.4)."""
    return _native.kang_im(_strains(strains), float(c11), float(c12), float(c22), float(c66), criterion)


def sf420(strains: Any, temperature: float, time: float, criterion: str = "mixed") -> Result:
    """StratoFilm 420 pseudoelastic film at ``temperature`` K observed at ``time`` s, each strain
    applied as one increment at t = 0; g2 and a_σ from the returned stress (a fixed point per
    strain), Kang–Im when wrinkled. Stresses in Pa."""
    return _native.sf420(_strains(strains), float(temperature), float(time), criterion)


def cable(strains: Any, ea: float) -> np.ndarray:
    """Tendon axial force ``N = EA·ε`` for ε > 0, else 0 (``ea`` in N), over a 1-D array."""
    return _native.cable(np.ascontiguousarray(strains, dtype=np.float64).ravel(), float(ea))


def sf420_pseudoelastic(temperature: float, stress: Sequence[float], time: float) -> Dict[str, Any]:
    """SF420 held at a constant stress ``(S11, S22, T12)`` in **MPa** for ``time`` s at
    ``temperature`` K: what ``cleft materials sf420 --json`` prints.

    Keys: ``sigma_eff_MPa``, ``sigma0_MPa``, ``a_T``, ``a_sigma``, ``g2``, ``psi_s``,
    ``delta_D_per_MPa``, ``D11_per_MPa``, ``E11p_MPa`` (= 1/D11), ``E22p_MPa`` (= 1/(S22·D11)),
    ``S22``, ``stiffness_MPa`` (3×3 nested list, the exact inverse of the biaxial compliance).
    """
    s = [float(v) for v in stress]
    if len(s) != 3:
        from .errors import InputError

        raise InputError(f"stress: {len(s)} values; expected (S11, S22, T12) in MPa")
    return _native.sf420_pseudoelastic_report(float(temperature), s, float(time))

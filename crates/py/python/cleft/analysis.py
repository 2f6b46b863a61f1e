"""Closed-form design criteria and the CF6 dimensional analysis (PHYSICS.md §10, PROCEDURES.md §5).

Nothing here needs the solver: the criteria are formulas of the design, and the CF6 power law is
fitted to a table of clefting-test results (``data/cf6_study.csv`` holds the published one).

Angles are in radians unless a function takes ``degrees=True``. All functions accept numpy
arrays and broadcast.

Closed-form criteria
--------------------
* Calladine: a constant-angle design with ``n·α^2.5 > 34`` can gain volume by an inextensional
  buckling mode (:func:`calladine`).
* Farley: ``CF = 1000·sin(π/n)/sin(α/2)·cos((α − θ)/2)``, ``θ = 2π/n``; the design deploys when
  ``CF ≥ 16`` (:func:`farley_cf`). Modified: ``CF5 = CF/Σ_F`` with
  ``Σ_F = (2π)^{1/3}·γ_f/(b_c·V^{1/3})``; safe when ``CF5 > 120`` (:func:`farley_sigma`,
  :func:`farley_cf5`). The form ``cos(θ/2 − π/n)`` printed in some sources is identically 1 (a
  misprint) and is not used.

CF6 dimensional analysis
------------------------
``CF6 = k·g1^α1·g2^α2·…·g6^α6`` with the groups ``g1 = w_g/L_g``, ``g2 = N``,
``g3 = p_c·L_g/(E_f·t_f)``, ``g4 = p_c/γ_f``, ``g5 = γ_f/(b_c·L_g)``, ``g6 = −κ_f·ΔT_c``. Each
exponent is the least-squares slope of ``ln CF6`` against ``ln g_i`` over the base design and the
clefting tests that vary group ``i`` only (:func:`fit_cf6`); ``k`` then makes the law exact at the
base design. :func:`expand_exponents` rewrites the law in the design variables and
:func:`sensitivity` gives the change of CF6 for ±20 % in each of them.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import InputError

__all__ = [
    "calladine",
    "farley_cf",
    "farley_sigma",
    "farley_cf5",
    "criteria",
    "CALLADINE_LIMIT",
    "FARLEY_CF_LIMIT",
    "FARLEY_CF5_LIMIT",
    "CF6_CRITICAL",
    "GROUPS",
    "DESIGN_VARIABLES",
    "CF6Study",
    "CF6Fit",
    "SensitivityRow",
    "load_cf6_study",
    "fit_cf6",
    "round_published",
    "expand_exponents",
    "groups_from_variables",
    "sensitivity",
    "plot_sensitivity",
]

#: Calladine: ``n·α^2.5`` above this can gain volume by inextensional buckling.
CALLADINE_LIMIT = 34.0
#: Farley: the design deploys when ``CF ≥ 16``.
FARLEY_CF_LIMIT = 16.0
#: Farley modified: safe when ``CF5 > 120``.
FARLEY_CF5_LIMIT = 120.0
#: A clefting test with ``CF6 > 0.8`` (percent volume gain) is clefted.
CF6_CRITICAL = 0.8

#: The six dimensionless groups of the CF6 law, in order.
GROUPS = (
    "w_g/L_g",
    "N",
    "p_c*L_g/(E_f*t_f)",
    "p_c/gamma_f",
    "gamma_f/(b_c*L_g)",
    "-kappa_f*dT_c",
)

#: The design variables of the expanded CF6 law. ``E_f_t_f`` is the film's membrane stiffness
#: (Young's modulus × thickness, N/m) and ``gamma_f`` its weight per area (N/m²): the thickness
#: enters only through these two, so they are the independent variables (varying ``t_f`` alone
#: would move both). ``minus_dT_c`` is ``−ΔT_c`` (the clefting test is colder than the reference,
#: ΔT_c < 0).
DESIGN_VARIABLES = (
    "L_g",
    "w_g",
    "N",
    "kappa_f",
    "minus_dT_c",
    "p_c",
    "b_c",
    "E_f_t_f",
    "gamma_f",
)

Float = Union[float, NDArray[np.float64]]


def _angle(alpha: ArrayLike, degrees: bool) -> NDArray[np.float64]:
    a = np.asarray(alpha, dtype=float)
    return np.radians(a) if degrees else a


def _scalar(x: NDArray[np.float64]) -> Float:
    return float(x) if np.ndim(x) == 0 else x


def calladine(n: ArrayLike, alpha: ArrayLike, *, degrees: bool = False) -> Float:
    """Calladine's parameter ``n·α^2.5`` (α the bulge angle, radians unless ``degrees``).

    Above :data:`CALLADINE_LIMIT` (34) a constant-angle design can gain volume by an
    inextensional buckling mode.
    """
    a = _angle(alpha, degrees)
    return _scalar(np.asarray(n, dtype=float) * a**2.5)


def farley_cf(n: ArrayLike, alpha: ArrayLike, *, degrees: bool = False) -> Float:
    """Farley's cleft factor ``CF = 1000·sin(π/n)/sin(α/2)·cos((α − θ)/2)``, ``θ = 2π/n``.

    ``n`` is the number of lobes (gores), ``α`` the bulge angle (radians unless ``degrees``).
    A design deploys when ``CF ≥ 16`` (:data:`FARLEY_CF_LIMIT`).
    """
    n = np.asarray(n, dtype=float)
    a = _angle(alpha, degrees)
    theta = 2.0 * np.pi / n
    return _scalar(1000.0 * np.sin(np.pi / n) / np.sin(a / 2.0) * np.cos((a - theta) / 2.0))


def farley_sigma(gamma_f: ArrayLike, b_c: ArrayLike, volume: ArrayLike) -> Float:
    """Farley's scale ``Σ_F = (2π)^{1/3}·γ_f/(b_c·λ_F)``, ``λ_F = V^{1/3}``.

    ``γ_f = ρ_f·g·t_f`` is the film weight per area (N/m²), ``b_c`` the specific buoyancy of the
    clefting test (N/m³) and ``V`` the balloon volume (m³).
    """
    g = np.asarray(gamma_f, dtype=float)
    b = np.asarray(b_c, dtype=float)
    v = np.asarray(volume, dtype=float)
    return _scalar((2.0 * np.pi) ** (1.0 / 3.0) * g / (b * np.cbrt(v)))


def farley_cf5(
    n: ArrayLike,
    alpha: ArrayLike,
    gamma_f: ArrayLike,
    b_c: ArrayLike,
    volume: ArrayLike,
    *,
    degrees: bool = False,
) -> Float:
    """Farley's modified cleft factor ``CF5 = CF/Σ_F``; safe when ``CF5 > 120``.

    Note (REFERENCE.md): the CF5 column of the published study is about half of this formula's
    value and cannot be reproduced from it; the formula is implemented as stated.
    """
    cf = np.asarray(farley_cf(n, alpha, degrees=degrees))
    return _scalar(cf / np.asarray(farley_sigma(gamma_f, b_c, volume)))


def criteria(design: Mapping[str, Any]) -> Dict[str, Any]:
    """Every closed-form criterion of one design given as a flat mapping.

    Keys used: ``n`` (lobes), ``alpha_deg`` (equatorial bulge angle, degrees) and, for Σ_F and
    CF5, ``gamma_f`` (N/m²), ``b_c`` (N/m³) and ``volume`` (m³). Other keys (for instance the
    clefting-test temperature step ``dT_c``) are ignored: none of these criteria depends on them.
    Returns ``CF``, ``calladine``, and, when the Σ_F inputs are present, ``sigma_F`` and ``CF5``,
    each with its verdict (``deploys_farley``: CF ≥ 16, ``calladine_unstable``: n·α^2.5 > 34,
    ``safe_cf5``: CF5 > 120).
    """
    for key in ("n", "alpha_deg"):
        if key not in design:
            raise InputError("missing; criteria need `n` and `alpha_deg`", field=key)
    n = float(design["n"])
    alpha = math.radians(float(design["alpha_deg"]))
    out: Dict[str, Any] = {}
    out["CF"] = float(farley_cf(n, alpha))
    out["deploys_farley"] = out["CF"] >= FARLEY_CF_LIMIT
    out["calladine"] = float(calladine(n, alpha))
    out["calladine_unstable"] = out["calladine"] > CALLADINE_LIMIT
    if all(k in design for k in ("gamma_f", "b_c", "volume")):
        out["sigma_F"] = float(farley_sigma(design["gamma_f"], design["b_c"], design["volume"]))
        out["CF5"] = out["CF"] / out["sigma_F"]
        out["safe_cf5"] = out["CF5"] > FARLEY_CF5_LIMIT
    return out


# --------------------------------------------------------------------------------------------
# CF6 study table
# --------------------------------------------------------------------------------------------


@dataclass
class CF6Study:
    """A table of clefting tests for the CF6 fit (one row per test).

    ``varied_group`` is 0 for the base design and 1…6 for a test that varies that group;
    ``groups`` has shape (rows, 6) in the order of :data:`GROUPS`; ``cf6`` is the CF6 value to fit
    (percent); ``v_sym``/``v_cleft`` the volumes (m³) if known (NaN otherwise).
    """

    case: List[str]
    varied_group: NDArray[np.int64]
    groups: NDArray[np.float64]
    cf6: NDArray[np.float64]
    v_sym: NDArray[np.float64]
    v_cleft: NDArray[np.float64]
    clefted: List[Optional[bool]]
    source: Optional[str] = None

    @property
    def cf6_from_volumes(self) -> NDArray[np.float64]:
        """``(V_cleft/V_sym − 1)·100`` from the volume columns (may differ from ``cf6``)."""
        return (self.v_cleft / self.v_sym - 1.0) * 100.0

    def __len__(self) -> int:
        return len(self.case)

    def to_records(self) -> List[Dict[str, Any]]:
        """The table as a list of dicts (one per row), columns as in the CSV."""
        rows = []
        for i, c in enumerate(self.case):
            row: Dict[str, Any] = {"case": c, "varied_group": int(self.varied_group[i])}
            for j in range(6):
                row[f"g{j + 1}"] = float(self.groups[i, j])
            row.update(
                V_sym=float(self.v_sym[i]),
                V_cleft=float(self.v_cleft[i]),
                CF6=float(self.cf6[i]),
                clefted=self.clefted[i],
            )
            rows.append(row)
        return rows


_REQUIRED = ("case", "varied_group", "g1", "g2", "g3", "g4", "g5", "g6", "CF6")


def _parse_float(text: Any, path: Optional[str], where: str) -> float:
    try:
        return float(text)
    except (TypeError, ValueError):
        raise InputError(f"{text!r} is not a number", path=path, field=where) from None


def _study_from_records(records: Sequence[Mapping[str, Any]], path: Optional[str]) -> CF6Study:
    if not records:
        raise InputError("the table has no rows", path=path)
    missing = [c for c in _REQUIRED if c not in records[0]]
    if missing:
        raise InputError(
            f"missing column(s) {', '.join(missing)}; need {', '.join(_REQUIRED)}", path=path
        )
    case: List[str] = []
    varied = []
    groups = []
    cf6 = []
    vs = []
    vc = []
    clefted: List[Optional[bool]] = []
    for i, r in enumerate(records):
        name = str(r["case"])
        where = f"row {i + 1} (case {name})"
        vg = r["varied_group"]
        if vg is None or (isinstance(vg, float) and math.isnan(vg)) or str(vg).strip() == "":
            vgi = 0
        else:
            vgi = int(_parse_float(vg, path, f"{where}.varied_group"))
            if not 0 <= vgi <= 6:
                raise InputError(
                    f"varied_group is {vgi}; use 1…6, or 0 / empty for the base design",
                    path=path,
                    field=f"{where}.varied_group",
                )
        g = [_parse_float(r[f"g{j}"], path, f"{where}.g{j}") for j in range(1, 7)]
        value = _parse_float(r["CF6"], path, f"{where}.CF6")
        for j, x in enumerate(g + [value]):
            if not x > 0.0:
                col = f"g{j + 1}" if j < 6 else "CF6"
                raise InputError(
                    f"is {x}; the log–log fit needs positive values", path=path, field=f"{where}.{col}"
                )
        case.append(name)
        varied.append(vgi)
        groups.append(g)
        cf6.append(value)
        vs.append(_parse_float(r.get("V_sym", "nan"), path, f"{where}.V_sym"))
        vc.append(_parse_float(r.get("V_cleft", "nan"), path, f"{where}.V_cleft"))
        c = r.get("clefted")
        if isinstance(c, str):
            c = {"Y": True, "N": False}.get(c.strip().upper())
        clefted.append(None if c is None else bool(c))
    return CF6Study(
        case=case,
        varied_group=np.array(varied, dtype=np.int64),
        groups=np.array(groups, dtype=float),
        cf6=np.array(cf6, dtype=float),
        v_sym=np.array(vs, dtype=float),
        v_cleft=np.array(vc, dtype=float),
        clefted=clefted,
        source=path,
    )


def load_cf6_study(path: Union[str, Path]) -> CF6Study:
    """Read a CF6 study CSV (the layout of ``data/cf6_study.csv``; lines starting with ``#`` are
    comments). Columns: ``case, varied_group, g1…g6, V_sym, V_cleft, CF6, clefted``; an empty
    ``varied_group`` (or 0) marks the base design. Bad values raise :class:`~cleft.InputError` naming
    the file, the row and the column.
    """
    p = str(path)
    try:
        with open(p, newline="", encoding="utf-8") as fh:
            lines = [ln for ln in fh if ln.strip() and not ln.lstrip().startswith("#")]
    except OSError as e:
        raise InputError(f"cannot read the study table: {e.strerror}", path=p) from None
    return _study_from_records(list(csv.DictReader(lines)), p)


def _as_study(table: Any) -> CF6Study:
    if isinstance(table, CF6Study):
        return table
    if isinstance(table, (str, Path)):
        return load_cf6_study(table)
    if hasattr(table, "to_dict") and hasattr(table, "columns"):  # pandas DataFrame
        return _study_from_records(table.to_dict("records"), None)
    if isinstance(table, Mapping):  # column name -> sequence
        cols = list(table.keys())
        n = len(table[cols[0]])
        return _study_from_records([{c: table[c][i] for c in cols} for i in range(n)], None)
    return _study_from_records(list(table), None)


# --------------------------------------------------------------------------------------------
# The fit
# --------------------------------------------------------------------------------------------


def round_published(exponents: ArrayLike, *, sig: int = 4, decimals: int = 3) -> NDArray[np.float64]:
    """Round exponents the way the published study printed them: to ``decimals`` decimals and to
    at most ``sig`` significant figures (13.748 → 13.75, 0.72947 → 0.729, −2.31701 → −2.317)."""
    out = []
    for a in np.asarray(exponents, dtype=float).ravel():
        a = round(float(a), decimals)
        if a != 0.0:
            a = round(a, sig - 1 - int(math.floor(math.log10(abs(a)))))
        out.append(a)
    return np.array(out).reshape(np.shape(exponents))


@dataclass
class CF6Fit:
    """The fitted CF6 power law ``CF6 = k·∏ g_i^α_i``.

    ``exponents`` (α1…α6) are the unrounded least-squares slopes and ``k`` the prefactor that makes
    the law exact at the base design with them; ``exponents_rounded``/``k_rounded`` are the same
    with the exponents rounded as published (:func:`round_published`). ``cf6_fitted`` is the law
    (unrounded) evaluated at every row of ``study``; ``residual_log`` the per-group RMS residual of
    the log–log fit (0 when a group has only two points).
    """

    exponents: NDArray[np.float64]
    k: float
    exponents_rounded: NDArray[np.float64]
    k_rounded: float
    base_groups: NDArray[np.float64]
    base_cf6: float
    cf6_fitted: NDArray[np.float64]
    residual_log: NDArray[np.float64]
    study: CF6Study = field(repr=False)

    def k_for(self, exponents: ArrayLike) -> float:
        """The prefactor that makes the law exact at the base design for the given exponents."""
        a = np.asarray(exponents, dtype=float)
        return float(self.base_cf6 / np.prod(self.base_groups**a))

    def predict(self, groups: ArrayLike, *, rounded: bool = False) -> Float:
        """CF6 from the law at ``groups`` (shape (6,) or (m, 6))."""
        g = np.asarray(groups, dtype=float)
        a = self.exponents_rounded if rounded else self.exponents
        k = self.k_rounded if rounded else self.k
        return _scalar(k * np.prod(g**a, axis=-1))

    def table(self) -> List[Dict[str, Any]]:
        """The study rows with the fitted column ``CF6_fit`` added."""
        rows = self.study.to_records()
        for r, f in zip(rows, self.cf6_fitted):
            r["CF6_fit"] = float(f)
        return rows


def fit_cf6(table: Any) -> CF6Fit:
    """Fit the CF6 power law to a table of clefting tests (PROCEDURES.md §5, PHYSICS.md §10).

    ``table`` is a :class:`CF6Study`, a path to a study CSV, a pandas DataFrame, a mapping of
    columns or a list of row dicts with the columns of :func:`load_cf6_study`.

    For each group ``i`` the exponent ``α_i`` is the least-squares slope of ``ln CF6`` against
    ``ln g_i`` over the base design and the rows with ``varied_group == i`` (the other groups are
    held at the base values in those tests, so the slope is the partial exponent). The ``CF6``
    column is used as given (for the published table it differs from the volumes in row 4b; see
    the CSV notes). ``k = CF6_base / ∏ g_base,i^α_i``.
    """
    study = _as_study(table)
    base_rows = np.flatnonzero(study.varied_group == 0)
    if len(base_rows) != 1:
        raise InputError(
            f"needs exactly one base-design row (empty varied_group), found {len(base_rows)}",
            path=study.source,
            field="varied_group",
        )
    b = int(base_rows[0])
    base_groups = study.groups[b].copy()
    base_cf6 = float(study.cf6[b])
    exps = np.zeros(6)
    resid = np.zeros(6)
    for i in range(6):
        rows = np.concatenate([[b], np.flatnonzero(study.varied_group == i + 1)])
        x = np.log(study.groups[rows, i])
        y = np.log(study.cf6[rows])
        if len(rows) < 2 or np.ptp(x) == 0.0:
            raise InputError(
                f"group g{i + 1} ({GROUPS[i]}) is not varied: need at least one test with "
                f"varied_group = {i + 1} and a g{i + 1} different from the base design",
                path=study.source,
                field=f"g{i + 1}",
            )
        slope, intercept = np.polyfit(x, y, 1)
        exps[i] = slope
        resid[i] = float(np.sqrt(np.mean((y - (slope * x + intercept)) ** 2)))
    k = float(base_cf6 / np.prod(base_groups**exps))
    rounded = round_published(exps)
    k_rounded = float(base_cf6 / np.prod(base_groups**rounded))
    fitted = k * np.prod(study.groups**exps, axis=1)
    return CF6Fit(
        exponents=exps,
        k=k,
        exponents_rounded=rounded,
        k_rounded=k_rounded,
        base_groups=base_groups,
        base_cf6=base_cf6,
        cf6_fitted=fitted,
        residual_log=resid,
        study=study,
    )


def expand_exponents(fit: Union[CF6Fit, ArrayLike], *, rounded: bool = False) -> Dict[str, float]:
    """The CF6 law's exponent of each design variable (keys :data:`DESIGN_VARIABLES`).

    From the groups: ``L_g: −α1 + α3 − α5``, ``w_g: α1``, ``N: α2``, ``κ_f, −ΔT_c: α6``,
    ``p_c: α3 + α4``, ``b_c: −α5``, ``E_f·t_f: −α3``, ``γ_f: α5 − α4``. ``fit`` is a
    :class:`CF6Fit` (``rounded`` picks its rounded exponents) or the six exponents themselves.
    """
    if isinstance(fit, CF6Fit):
        a = fit.exponents_rounded if rounded else fit.exponents
    else:
        a = np.asarray(fit, dtype=float)
        if a.shape != (6,):
            raise InputError(f"needs six exponents, got shape {a.shape}", field="fit")
    a1, a2, a3, a4, a5, a6 = (float(x) for x in a)
    return {
        "L_g": -a1 + a3 - a5,
        "w_g": a1,
        "N": a2,
        "kappa_f": a6,
        "minus_dT_c": a6,
        "p_c": a3 + a4,
        "b_c": -a5,
        "E_f_t_f": -a3,
        "gamma_f": a5 - a4,
    }


def _variables(base: Mapping[str, float]) -> Dict[str, float]:
    """Normalise a design-variable mapping: accepts ``dT_c`` for ``−minus_dT_c`` and ``E_f`` with
    ``t_f`` for ``E_f_t_f``."""
    v = dict(base)
    if "minus_dT_c" not in v and "dT_c" in v:
        v["minus_dT_c"] = -float(v.pop("dT_c"))
    if "E_f_t_f" not in v and "E_f" in v and "t_f" in v:
        v["E_f_t_f"] = float(v.pop("E_f")) * float(v.pop("t_f"))
    for name in DESIGN_VARIABLES:
        if name not in v:
            raise InputError(
                f"missing; the design variables are {', '.join(DESIGN_VARIABLES)} "
                "(or dT_c for minus_dT_c, E_f and t_f for E_f_t_f)",
                field=name,
            )
        if not float(v[name]) > 0.0:
            raise InputError(
                f"is {v[name]}; must be positive (ΔT_c itself must be negative)", field=name
            )
    return {name: float(v[name]) for name in DESIGN_VARIABLES}


def groups_from_variables(base: Mapping[str, float]) -> NDArray[np.float64]:
    """The six groups g1…g6 of a design given by its variables (see :data:`DESIGN_VARIABLES`)."""
    v = _variables(base)
    return np.array(
        [
            v["w_g"] / v["L_g"],
            v["N"],
            v["p_c"] * v["L_g"] / v["E_f_t_f"],
            v["p_c"] / v["gamma_f"],
            v["gamma_f"] / (v["b_c"] * v["L_g"]),
            v["kappa_f"] * v["minus_dT_c"],
        ]
    )


@dataclass
class SensitivityRow:
    """CF6 at the base design and with one design variable scaled by ``1 − rel`` and ``1 + rel``."""

    variable: str
    exponent: float
    cf6_base: float
    cf6_minus: float
    cf6_plus: float
    rel: float

    @property
    def change_minus_pct(self) -> float:
        return (self.cf6_minus / self.cf6_base - 1.0) * 100.0

    @property
    def change_plus_pct(self) -> float:
        return (self.cf6_plus / self.cf6_base - 1.0) * 100.0


def sensitivity(
    fit: CF6Fit, base: Mapping[str, float], rel: float = 0.2, *, rounded: bool = False
) -> List[SensitivityRow]:
    """The change of CF6 for ``±rel`` (default ±20 %) in each design variable of ``base``.

    ``base`` maps :data:`DESIGN_VARIABLES` to values (``dT_c`` and ``E_f``, ``t_f`` are accepted
    too). Each perturbed design is evaluated through its groups with the fitted law, so the result
    also holds the absolute CF6 values to compare with :data:`CF6_CRITICAL`. Rows are sorted by
    the spread ``|CF6₊ − CF6₋|``, largest first (the order of a tornado chart).
    """
    if not 0.0 < rel < 1.0:
        raise InputError(f"is {rel}; use a fraction in (0, 1), e.g. 0.2 for ±20 %", field="rel")
    v = _variables(base)
    expo = expand_exponents(fit, rounded=rounded)
    cf6_0 = float(fit.predict(groups_from_variables(v), rounded=rounded))
    rows = []
    for name in DESIGN_VARIABLES:
        vals = []
        for s in (1.0 - rel, 1.0 + rel):
            w = dict(v)
            w[name] *= s
            vals.append(float(fit.predict(groups_from_variables(w), rounded=rounded)))
        rows.append(SensitivityRow(name, expo[name], cf6_0, vals[0], vals[1], rel))
    rows.sort(key=lambda r: abs(r.cf6_plus - r.cf6_minus), reverse=True)
    return rows


_LABELS = {
    "L_g": r"gore length $L_g$",
    "w_g": r"gore width $w_g$",
    "N": r"lobes $N$",
    "kappa_f": r"film $\kappa_f$",
    "minus_dT_c": r"$-\Delta T_c$",
    "p_c": r"pressure $p_c$",
    "b_c": r"buoyancy $b_c$",
    "E_f_t_f": r"film $E_f t_f$",
    "gamma_f": r"film weight $\gamma_f$",
}


def plot_sensitivity(rows: Sequence[SensitivityRow], *, ax: Any = None, critical: float = CF6_CRITICAL):
    """A tornado chart of :func:`sensitivity`: for each variable a bar from the base CF6 to CF6 at
    ``−rel`` and one to CF6 at ``+rel``, on a logarithmic CF6 axis (a power law makes the changes
    multiplicative), with the base value and the critical CF6 (0.8) marked. Returns the Figure.
    """
    import matplotlib.pyplot as plt  # lazy: analysis works without matplotlib

    if not rows:
        raise InputError("no sensitivity rows to plot", field="rows")
    if ax is None:
        fig, ax = plt.subplots(figsize=(7.0, 0.45 * len(rows) + 1.6), layout="constrained")
    else:
        fig = ax.figure
    base = rows[0].cf6_base
    rel = rows[0].rel
    y = np.arange(len(rows))[::-1]
    for yi, r in zip(y, rows):
        for val, color in ((r.cf6_minus, "tab:blue"), (r.cf6_plus, "tab:red")):
            lo, hi = sorted((base, val))
            ax.barh(yi, hi - lo, left=lo, height=0.6, color=color)
        ax.text(
            max(base, r.cf6_minus, r.cf6_plus) * 1.08,
            yi,
            f"exp {r.exponent:+.3g}",
            va="center",
            fontsize=8,
        )
    ax.set_xscale("log")
    ax.set_yticks(y, [_LABELS.get(r.variable, r.variable) for r in rows])
    from matplotlib.patches import Patch

    ax.axvline(base, color="k", lw=1.0, label=f"base CF6 = {base:.3g}")
    ax.axvline(critical, color="k", ls="--", lw=1.0, label=f"critical CF6 = {critical:g}")
    handles, _ = ax.get_legend_handles_labels()
    handles += [
        Patch(color="tab:blue", label=f"variable × {1 - rel:g}"),
        Patch(color="tab:red", label=f"variable × {1 + rel:g}"),
    ]
    ax.set_xlabel("CF6 (% volume gain of the clefted equilibrium)")
    ax.set_title(f"Sensitivity of CF6 to ±{rel * 100:g} % in each design variable")
    lo = min(min(r.cf6_minus, r.cf6_plus) for r in rows)
    hi = max(max(r.cf6_minus, r.cf6_plus) for r in rows)
    ax.set_xlim(min(lo, critical) / 2.0, max(hi, critical) * 4.0)
    ax.legend(handles=handles, loc="lower right", fontsize=8)
    return fig

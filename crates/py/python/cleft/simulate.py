"""The simulation procedures: :func:`shear` (the membrane benchmark), :func:`inflate` (the
symmetric inflation of a balloon design) and :func:`cleft_test` (the constraint-shift clefting
test). Each runs the Rust solver with the GIL released and returns a result object:
``summary`` (a dict with the same keys as the CLI's ``--json``) and numpy arrays handed over by
the native layer without copies.

Progress: ``progress`` is called with a dict ``{"event", "step", "step_index", "method",
"iteration", "fraction", "time", "residual", "strain_energy", "kinetic_energy"}`` at each step
start and end and about every 1% of an explicit step (every 200 iterations of a quasi-static
relaxation); ``event`` is ``"step_start"``, ``"progress"`` or ``"step_end"``, ``fraction`` the
progress through the step in [0, 1]; ``residual`` (relative out-of-balance force) and the energies
are ``None`` until the solver has reported them.

Stopping: an exception raised by the callback, or Ctrl-C (``KeyboardInterrupt``), stops the
solver at its next check; files being written are finalised and marked incomplete, and the
exception is raised from the call once the solver has returned.

Errors (:mod:`cleft.errors`): bad arguments raise :class:`cleft.InputError` naming the field;
a diverged or non-converged solve :class:`cleft.DivergedError`.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Dict, List, Mapping, Optional, Tuple, Union

import numpy as np

from . import _cleft
from .errors import DivergedError

__all__ = ["ShearResult", "shear", "InflateResult", "inflate", "CleftTestResult", "cleft_test"]

Progress = Callable[[Dict[str, Any]], Any]
DesignLike = Union[str, "os.PathLike[str]", Mapping[str, Any]]


def _data_dir() -> Optional[Path]:
    """The data folder: ``$CLEFT_DATA`` if set, else ``data/`` of the source tree this package
    was installed from (``maturin develop`` / an editable install)."""
    env = os.environ.get("CLEFT_DATA")
    if env:
        return Path(env)
    here = Path(__file__).resolve()
    for parent in here.parents:
        if (parent / "data" / "sf420_shear_tests.csv").is_file():
            return parent / "data"
    return None


@dataclass(frozen=True, repr=False)
class ShearResult:
    """A shear test (PROCEDURES.md §1).

    ``summary``: the keys of ``cleft shear --json`` (``sigma1_mid_MPa`` — mean major principal
    PK2 stress along the mid-height line over the central third —, ``stress_measure``,
    ``sigma1_exact_MPa``, ``sigma2_min_MPa``, ``wrinkle_angle_mid_deg``, ``strain_energy_mJ``,
    ``shear_force_N``, ``shear_force_end_of_ramp_N``, ``n_triangles``, ``wall_s``, …).

    Arrays (final state; ``n`` nodes, ``m`` triangles): ``reference_positions``, ``positions``
    (n, 3) m; ``triangles`` (m, 3) uint32; ``stress_pk2`` (m, 3) ``(S11, S22, S12)`` Pa in
    material axes; ``principal_pk2`` (m, 2) ``(S_I, S_II)`` Pa; ``stress_cauchy_local`` (m, 3) Pa
    in the element's local frame; ``state`` (m,) uint8 (0 taut, 1 wrinkled, 2 slack); ``angle``
    (m,) rad, major stress / wrinkle direction from material axis 1; ``strain_energy_density``
    (m,) J/m², each triangle's strain energy per unit reference area. ``history``: arrays
    ``time``, ``displacement``, ``shear_force``, ``strain_energy``, ``kinetic_energy`` at every
    frame. ``segments``: strain energy and shear force at the end of each segment (``ramp``,
    ``hold``, ``unload``). ``corners``: per corner (bottom-left, bottom-right, top-right,
    top-left) the triangles touching it, how many are slack and their largest major PK2 stress
    (Pa). ``files``: what was written to ``out``. ``progress_calls``: how often the callback ran.
    """

    summary: Dict[str, Any]
    reference_positions: np.ndarray
    positions: np.ndarray
    triangles: np.ndarray
    stress_pk2: np.ndarray
    principal_pk2: np.ndarray
    stress_cauchy_local: np.ndarray
    state: np.ndarray
    angle: np.ndarray
    strain_energy_density: np.ndarray
    history: Dict[str, np.ndarray]
    segments: Dict[str, Dict[str, float]]
    corners: List[Dict[str, Any]]
    out: Optional[Path] = None
    files: List[Path] = field(default_factory=list)
    progress_calls: int = 0

    def to_dict(self) -> Dict[str, Any]:
        """The summary (a copy), e.g. one row of a table."""
        return dict(self.summary)

    def __repr__(self) -> str:
        s = self.summary
        return (
            f"ShearResult({s.get('material')}, {s.get('method')}, "
            f"n_triangles={s.get('n_triangles')}, sigma1_mid_MPa={s.get('sigma1_mid_MPa'):.4g})"
        )


def shear(
    material: str = "isotropic",
    test: Optional[str] = None,
    increments: int = 2,
    method: str = "quasi-static",
    triangles: int = 2000,
    out: Optional[Union[str, Path]] = None,
    progress: Optional[Progress] = None,
    *,
    tests_file: Optional[Union[str, Path]] = None,
    superposition: str = "separate",
) -> ShearResult:
    """Run the membrane shear test (PROCEDURES.md §1); the same run as ``cleft shear`` with the
    same arguments and defaults, and ``summary`` equal to its ``--json`` output.

    ``material``: ``"isotropic"`` (the Wong–Pellegrino sheet) or ``"sf420"``. ``test``: a test
    of ``data/sf420_shear_tests.csv`` (SF420 only; default ``"b"``). ``increments``:
    pseudoelastic increments per loading ramp, 1–3 (SF420; the isotropic law has none).
    ``method``: ``"quasi-static"`` or ``"explicit"``. ``triangles``: approximate mesh size
    (4 … 5 000 000). ``out``: a folder that receives ``shear.mcap``, the VTU series
    ``shear_*.vtu`` + ``shear.pvd`` and ``force_history.csv`` (an interrupted run leaves them
    finalised, the MCAP marked ``complete = "false"``). ``progress``: a callback, see the module
    docs. ``tests_file``: another SF420 tests table (default: ``$CLEFT_DATA`` or the source
    tree's ``data/``). ``superposition``: how the SF420 increments combine, ``"separate"``
    (default, the reference's separate analyses) or ``"coupled"``, like ``--superposition``.
    """
    if tests_file is None:
        data = _data_dir()
        tests_file = data / "sf420_shear_tests.csv" if data is not None else None
    raw = _cleft.shear(
        material,
        test,
        increments,
        method,
        triangles,
        None if out is None else str(out),
        progress,
        None if tests_file is None else str(tests_file),
        superposition,
    )
    files = [Path(p) for p in raw.pop("files")]
    return ShearResult(out=None if out is None else Path(out), files=files, **raw)


@dataclass(frozen=True, repr=False)
class InflateResult:
    """A symmetric inflation (PROCEDURES.md §2).

    ``summary``: the keys of ``cleft inflate --json`` — the case (``design``, ``symmetry``,
    ``resolution``, ``dp_bottom_Pa``, ``gradient_Pa_m``, ``gravity_m_s2``), the final shape of
    the whole hull (``volume_m3``, ``height_m``, ``extent_m``, ``max_radius_m``), the strain
    energy (``strain_energy_J``, ``…_film_J``, ``…_tendon_J``, and ``strain_energy_hull_check_J``
    of the full hull evaluated from the replicated positions), ``equator_tendon_force_N``,
    ``cyclic_asymmetry_m``, ``n_triangles`` (hull), ``n_triangles_solved``, ``converged``,
    ``iterations``, ``wall_s`` and ``steps`` (per step: ``name``, ``converged``, ``iterations``,
    ``residual``, ``volume_m3``, ``strain_energy_j``, ``wall_s``, ``element_force_s`` — the
    seconds of it in the element force stage — and ``contact`` — list builds, candidates,
    seconds in the contact stage — when the run has self-contact).

    Arrays of the full hull at the end (for a sector run: replicated by rotation and mirroring
    and evaluated once as a hull model): ``initial_positions``, ``positions`` (n, 3) m;
    ``triangles`` (m, 3) and ``bars`` (b, 2) uint32; the film stresses ``stress_pk2`` (m, 3) in
    the element axes (1 meridional, 2 hoop), ``principal_pk2`` (m, 2), ``stress_cauchy_local``
    (m, 3) ``(σ_mm, σ_hh, σ_mh)`` Pa, ``state`` (m,) uint8 (0 taut, 1 wrinkled, 2 slack),
    ``angle`` (m,) rad, ``strain_energy_density`` (m,) J/m² (energy per unit reference area).
    ``tendon_forces``: per tendon (seam), the axial force (N) of every bar from bottom to top.
    """

    summary: Dict[str, Any]
    initial_positions: np.ndarray
    positions: np.ndarray
    triangles: np.ndarray
    bars: np.ndarray
    stress_pk2: np.ndarray
    principal_pk2: np.ndarray
    stress_cauchy_local: np.ndarray
    state: np.ndarray
    angle: np.ndarray
    strain_energy_density: np.ndarray
    tendon_forces: List[np.ndarray]
    out: Optional[Path] = None
    files: List[Path] = field(default_factory=list)
    progress_calls: int = 0

    def to_dict(self) -> Dict[str, Any]:
        """The summary (a copy), e.g. one row of a table."""
        return dict(self.summary)

    def __repr__(self) -> str:
        s = self.summary
        return (
            f"InflateResult({s.get('design')!r}, {s.get('symmetry')}, {s.get('resolution')}, "
            f"volume_m3={s.get('volume_m3'):.6g}, converged={s.get('converged')})"
        )


def inflate(
    design: DesignLike,
    resolution: str = "coarse",
    dp_bottom: Optional[float] = None,
    gradient: Optional[float] = None,
    gravity: Optional[float] = None,
    *,
    symmetry: str = "sector",
    pattern: Optional[str] = None,
    hold: int = 0,
    relaxation: str = "kinetic-damping",
    contact: bool = False,
    out: Optional[Union[str, Path]] = None,
    progress: Optional[Progress] = None,
) -> InflateResult:
    """Inflate a design symmetrically (PROCEDURES.md §2), like ``cleft inflate``: uniform
    ``Δp_D``, then the gradient and gravity, then ``hold`` constant-load restarts, each relaxed to
    equilibrium; ``summary`` equals the CLI's ``--json`` output.

    ``design``: the path of a design TOML file (``data/designs/*.toml``) or a dict with the same
    fields (checked by the same loader; errors name the dotted field). ``resolution``:
    ``coarse``, ``medium``, ``thesis``, ``fine`` or ``"MxQ"`` (divisions along the gore ×
    triangles across half a lobe, both even). ``dp_bottom`` (Pa), ``gradient`` (Pa/m),
    ``gravity`` (m/s²): override the design's ``[test_load]``. ``symmetry``: ``"sector"`` (half a
    lobe between mirror planes, replicated; hundreds of times cheaper) or ``"hull"``.
    ``pattern``: one of the design's alternative lobe patterns. ``relaxation``: the relaxation
    algorithm of every step, ``"kinetic-damping"`` (default), ``"fire"`` or
    ``"lbfgs"``, like ``--relaxation``. ``contact``: self-contact of the film in every step, like
    ``--contact on`` (off by default: the symmetric inflation folds nothing; the summary's
    ``intersections`` counts crossing film triangles of the hull either way). ``out``: a
    folder that receives
    ``inflate.mcap`` and ``inflate_*.vtu`` + ``inflate.pvd`` of the solved model and, for a
    sector run, ``hull.mcap`` + ``hull_*.vtu`` of the replicated hull. ``progress``: a callback,
    see the module docs.

    A step that misses its tolerance raises :class:`cleft.DivergedError` (the CLI exits 1);
    its ``result`` attribute holds the :class:`InflateResult` reached so far.
    """
    if isinstance(design, os.PathLike):
        design = os.fspath(design)
    raw = _cleft.inflate(
        design,
        resolution,
        symmetry,
        dp_bottom,
        gradient,
        gravity,
        hold,
        pattern,
        relaxation,
        bool(contact),
        None if out is None else str(out),
        progress,
    )
    files = [Path(p) for p in raw.pop("files")]
    converged = raw.pop("converged")
    result = InflateResult(out=None if out is None else Path(out), files=files, **raw)
    if not converged:
        _raise_not_converged("inflation", result)
    return result


@dataclass(frozen=True, repr=False)
class CleftTestResult:
    """A constraint-shift clefting test (PROCEDURES.md §3).

    ``summary``: the keys of ``cleft cleft-test --json`` — ``design``, ``n_triangles``,
    ``method``, ``relaxation``, ``V_sym_m3``, ``V_cleft_m3``, ``CF6`` (= (V_cleft/V_sym − 1)·100),
    ``clefted`` (CF6 > 0.8), ``lobes_ingested``, the strain energies and ``delta_strain_energy_J``,
    ``mean_pressure_pa``, ``delta_gas_potential_J``, ``delta_total_J``,
    ``delta_total_potential_J``, ``bottom_fitting_shift_m``, the seed's state (the shape the
    release starts from: ``seed_lateral_shift_m``, ``seed_lobes_ingested``,
    ``seed_intersections``), the tendon forces
    (``tendon_force_away_n``, ``…_max_n``, ``…_min_n``), ``height_m``, ``max_radius_m``,
    ``intersections``, ``contact``, ``converged``, ``iterations``, ``wall_s``, the follow-up
    (``raised_…``, with ``raise_to``) and ``steps`` (a step that stopped short of its tolerance
    lists ``residual_hotspots``: the ten nodes with the largest out-of-balance force where it
    stopped, with ``node``, ``position``, ``residual_n``, ``magnitude_n``, ``share`` and
    ``contact_n``).

    Arrays of the full hull (n nodes, m triangles): ``symmetric_positions`` and ``positions``
    (the end state) (n, 3) m; ``symmetric_cylindrical`` (n, 3) ``(r, θ, z)`` of every node in the
    symmetric state; ``dz``, ``dr`` (m) and ``dtheta`` (rad) (n,) at the end relative to the
    symmetric state, each about its own fitting axis; ``triangles`` (m, 3), ``bars`` (b, 2);
    the film stresses at the end (``stress_pk2``, ``principal_pk2``, ``stress_cauchy_local``,
    ``state``, ``angle``, ``strain_energy_density``, as in :class:`InflateResult`); ``stress_true`` and
    ``symmetric_stress_true`` (m, 2) true ``(σ_meridional, σ_hoop)`` Pa; ``tendon_forces`` and
    ``symmetric_tendon_forces``: per seam, bottom to top, N; ``tendon_stations``: per seam, where
    each of those bars sits (unstressed length from the tendon's bottom end to the bar's middle,
    m: the x axis to plot them against); ``cleft_seam``, ``away_seam``: the
    seam nearest the cleft and the one opposite; ``energy_history`` (k, 3): iteration, strain
    energy (J), kinetic energy (J) at every frame of the test; ``energy_steps``: each step of the
    test in order (seed, release sub-steps, follow-up) as ``(name, first row)``, the index in
    ``energy_history`` of the step's first frame.
    """

    summary: Dict[str, Any]
    symmetric_positions: np.ndarray
    positions: np.ndarray
    symmetric_cylindrical: np.ndarray
    dz: np.ndarray
    dr: np.ndarray
    dtheta: np.ndarray
    triangles: np.ndarray
    bars: np.ndarray
    stress_pk2: np.ndarray
    principal_pk2: np.ndarray
    stress_cauchy_local: np.ndarray
    state: np.ndarray
    angle: np.ndarray
    strain_energy_density: np.ndarray
    stress_true: np.ndarray
    symmetric_stress_true: np.ndarray
    tendon_forces: List[np.ndarray]
    symmetric_tendon_forces: List[np.ndarray]
    tendon_stations: List[np.ndarray]
    cleft_seam: int
    away_seam: int
    energy_history: np.ndarray
    out: Optional[Path] = None
    files: List[Path] = field(default_factory=list)
    progress_calls: int = 0
    energy_steps: List[Tuple[str, int]] = field(default_factory=list)

    def to_dict(self) -> Dict[str, Any]:
        """The summary (a copy), e.g. one row of a sweep's table."""
        return dict(self.summary)

    def __repr__(self) -> str:
        s = self.summary
        return (
            f"CleftTestResult({s.get('design')!r}, CF6={s.get('CF6'):.4g}, "
            f"clefted={s.get('clefted')}, converged={s.get('converged')})"
        )


def cleft_test(
    design: DesignLike,
    resolution: str = "coarse",
    dp_bottom: Optional[float] = None,
    gradient: Optional[float] = None,
    gravity: Optional[float] = None,
    *,
    method: str = "quasi-static",
    start: str = "sector",
    pattern: Optional[str] = None,
    raise_to: Optional[float] = None,
    contact: bool = True,
    top_fitting: str = "held",
    relaxation: str = "kinetic-damping",
    seed_max_iterations: Optional[int] = None,
    continue_unconverged_seed: bool = False,
    contact_rule: str = "ownership",
    rigid_mode_interval: int = 0,
    out: Optional[Union[str, Path]] = None,
    progress: Optional[Progress] = None,
) -> CleftTestResult:
    """Run the constraint-shift clefting test (PROCEDURES.md §3), like ``cleft cleft-test``:
    will this design stay clefted (CF6 > 0.8) or deploy? ``summary`` equals the CLI's ``--json``.

    ``design``: a design TOML path or a dict of its fields. ``resolution``, ``dp_bottom``,
    ``gradient``, ``gravity``, ``pattern``: as for :func:`inflate`. ``method``: the solution
    method of the clefting steps, ``"quasi-static"`` or ``"explicit"``. ``start``: where the
    symmetric state is solved, ``"sector"`` (replicated) or ``"hull"``. ``raise_to``: after the
    test, raise ``Δp_D`` to this value (Pa) and relax again. ``contact``: self-contact of the film
    in the clefting steps (on by default, like ``--contact on``; off lets the hull pass through
    itself). ``top_fitting``: how the top fitting is held during the test, ``"held"`` (default,
    translations fixed) or ``"free-vertical"`` (as in the symmetric inflation), like
    ``--top-fitting``. ``relaxation``: the algorithm of every quasi-static step (the symmetric
    start, and the clefting steps with ``method="quasi-static"``), ``"kinetic-damping"``
    (default), ``"fire"`` or ``"lbfgs"``, like ``--relaxation``. The end fittings' mass comes from the
    design's ``fittings.mass_kg`` (default 0). ``out``: a folder that receives
    ``cleft-test.mcap``, ``cleft-test_*.vtu`` + ``cleft-test.pvd``, the PNG figures and
    ``summary.json``. ``progress``: a callback, see the module docs.
    ``seed_max_iterations``: iteration cap of the seeding step alone (``--seed-max-iterations``;
    default the 500 000 of every step). ``continue_unconverged_seed``: go on with the release
    from the shape an unconverged seeding step reached (``--continue-unconverged-seed``); the
    summary's ``converged`` stays ``False`` (so this still raises), ``seed_converged`` and
    ``release_converged`` say which part missed its tolerance. ``contact_rule``: how a contact
    vertex's pairs are combined, ``"ownership"`` (default) or ``"inclusion-exclusion"``, like
    ``--contact-rule``. ``rigid_mode_interval``: with kinetic damping, correct the release
    and follow-up steps every this many iterations along the six rigid motions of the free film
    (``--rigid-mode-interval``; 0, the default: never); each such step's ``rigid_corrections``
    in the summary says how many were kept, undone and skipped.

    A step that misses its tolerance raises :class:`cleft.DivergedError` (the CLI exits 1); its
    ``result`` attribute holds the :class:`CleftTestResult` reached so far.
    """
    if isinstance(design, os.PathLike):
        design = os.fspath(design)
    raw = _cleft.cleft_test(
        design,
        resolution,
        method,
        dp_bottom,
        gradient,
        gravity,
        start,
        pattern,
        raise_to,
        contact,
        top_fitting,
        relaxation,
        None if out is None else str(out),
        progress,
        seed_max_iterations,
        continue_unconverged_seed,
        contact_rule,
        rigid_mode_interval,
    )
    files = [Path(p) for p in raw.pop("files")]
    converged = raw.pop("converged")
    result = CleftTestResult(out=None if out is None else Path(out), files=files, **raw)
    if not converged:
        _raise_not_converged("clefting test", result)
    return result


def _raise_not_converged(what: str, result: Any) -> None:
    bad = [s for s in result.summary["steps"] if not s["converged"]]
    step = bad[0] if bad else {"name": "?", "residual": None}
    err = DivergedError(
        f"the {what} did not converge: step {step['name']!r} stopped at relative residual "
        f"{step['residual']}; the state reached is in .result"
    )
    err.result = result  # type: ignore[attr-defined]
    raise err

"""Parameter sweeps: one independent clefting test per point of a grid of design changes
(PROCEDURES.md §5), on local processes or on any executor the caller already has.

    import cleft
    rows = cleft.sweep("data/designs/nasa-b1.toml",
                       {"lobes.alpha_deg": [45, 55, 65], "lobes.n": [180, 200]})

* ``base_design`` is a design dict or the path of a design TOML file (read with ``tomllib``).
* ``grid`` is either a dict ``{dotted.field.path: [values…]}`` (every combination, in the order
  of the keys, the last key varying fastest) or a list of dicts of overrides (one point each).
* Every point is the base design with its overrides applied by dotted path (``"film.E_MPa"``
  sets ``design["film"]["E_MPa"]``; list items by index, ``"tendons.0.EA"``). By default an
  override must name a field that exists in the base design, so a misspelt path is an error
  rather than a silently ignored value; ``strict=False`` allows new fields.
* ``executor`` is anything with ``submit(fn, *args, **kwargs)`` returning a future with
  ``.result()``: a :class:`concurrent.futures.ProcessPoolExecutor` (the default, created and shut
  down here), a ``ThreadPoolExecutor``, or a ``dask.distributed.Client`` (its ``submit`` has the
  same shape), so a sweep runs on a cluster unchanged.
* The default pool starts its workers with ``spawn``, never ``fork``: a forked child of a process
  that has already run the solver inherits rayon's thread pool without its threads and waits
  for them forever (the sweep hangs). Its workers run the solver on one rayon thread each
  (``RAYON_NUM_THREADS=1`` unless already set): the pool already runs one point per core, and
  more threads than cores make every point several times slower; the results are the same bits
  for any thread count. For your own executor pass ``mp_context=multiprocessing.get_context(
  "spawn")`` (Dask's workers are spawned already) and set ``RAYON_NUM_THREADS=1`` in the
  workers' environment (``LocalCluster(env={"RAYON_NUM_THREADS": "1"})``).
* ``runner(design, **options)`` runs one point; the default is the native clefting test
  ``cleft.cleft_test``, looked up when the sweep is called (so this module imports without the
  native module). A custom runner must be picklable (a module-level function) to go to other
  processes.
* The result of each point is a row dict: the overrides (by their dotted paths), ``point`` (the
  index), then the runner's result flattened: a dict as is, an object with ``to_dict()`` /
  ``summary()`` / a dataclass as its fields, anything else under ``result``. With
  ``errors="record"`` a failing point gives a row with ``error`` (the message) instead of stopping
  the sweep. ``as_frame=True`` returns a pandas DataFrame (pandas must be installed).
"""

from __future__ import annotations

import copy
import dataclasses
import itertools
from pathlib import Path
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Union

from .errors import CleftError, InputError

__all__ = ["sweep", "load_design", "apply_overrides", "grid_points"]

Design = Dict[str, Any]
Grid = Union[Mapping[str, Sequence[Any]], Sequence[Mapping[str, Any]]]


def load_design(design: Union[str, Path, Mapping[str, Any]]) -> Design:
    """A design as a dict: a mapping is deep-copied, a path is read as TOML."""
    if isinstance(design, Mapping):
        return copy.deepcopy(dict(design))
    if isinstance(design, (str, Path)):
        try:
            import tomllib
        except ModuleNotFoundError:  # Python < 3.11
            import tomli as tomllib  # type: ignore[no-redef]
        p = str(design)
        try:
            with open(p, "rb") as fh:
                return tomllib.load(fh)
        except OSError as e:
            raise InputError(f"cannot read the design file: {e.strerror}", path=p) from None
        except tomllib.TOMLDecodeError as e:
            raise InputError(f"is not valid TOML: {e}", path=p) from None
    raise InputError(
        f"is a {type(design).__name__}; pass a dict or the path of a design TOML file",
        field="base_design",
    )


def apply_overrides(design: Mapping[str, Any], overrides: Mapping[str, Any], *, strict: bool = True) -> Design:
    """A deep copy of ``design`` with each ``dotted.path: value`` of ``overrides`` set.

    Path parts index tables by key and arrays by integer position. With ``strict`` (the
    default) the path must already exist in ``design``; otherwise missing tables are created.
    """
    out = copy.deepcopy(dict(design))
    for path, value in overrides.items():
        if not isinstance(path, str) or not path:
            raise InputError("must be a non-empty dotted path string", field=repr(path))
        parts = path.split(".")
        node: Any = out
        for depth, part in enumerate(parts):
            last = depth == len(parts) - 1
            where = ".".join(parts[: depth + 1])
            if isinstance(node, list):
                try:
                    idx = int(part)
                    node[idx]  # noqa: B018 - bounds check
                except (ValueError, IndexError):
                    raise InputError(
                        f"`{part}` is not an index of a list of {len(node)} items", field=where
                    ) from None
                if last:
                    node[idx] = value
                else:
                    node = node[idx]
            elif isinstance(node, dict):
                if part not in node:
                    if strict:
                        have = ", ".join(sorted(map(str, node))) or "nothing"
                        raise InputError(
                            f"not in the base design (it has {have}); check the spelling, or "
                            "pass strict=False to add new fields",
                            field=where,
                        )
                    if not last:
                        node[part] = {}
                if last:
                    node[part] = value
                else:
                    node = node[part]
            else:
                raise InputError(
                    f"`{'.'.join(parts[:depth])}` is a {type(node).__name__}, not a table",
                    field=where,
                )
    return out


def grid_points(grid: Grid) -> List[Dict[str, Any]]:
    """The list of override dicts of a grid (Cartesian product of a dict of lists, or the list
    of dicts itself)."""
    if isinstance(grid, Mapping):
        keys = list(grid)
        values = []
        for k in keys:
            v = grid[k]
            if isinstance(v, (str, bytes)) or not hasattr(v, "__iter__"):
                raise InputError("must be a list of values", field=f"grid.{k}")
            v = list(v)
            if not v:
                raise InputError("is an empty list; give at least one value", field=f"grid.{k}")
            values.append(v)
        return [dict(zip(keys, combo)) for combo in itertools.product(*values)]
    points = list(grid)
    for i, p in enumerate(points):
        if not isinstance(p, Mapping):
            raise InputError(
                f"is a {type(p).__name__}; a grid list must hold dicts of overrides",
                field=f"grid[{i}]",
            )
    return [dict(p) for p in points]


def _single_threaded_worker() -> None:
    """Initializer of the default pool's workers: one rayon thread per point (see the module
    docs). Read by rayon when the solver first runs in the worker, so it is set before that."""
    import os

    os.environ.setdefault("RAYON_NUM_THREADS", "1")


def _default_runner() -> Callable[..., Any]:
    """The native clefting test, resolved at call time."""
    import cleft

    fn = getattr(cleft, "cleft_test", None)
    if fn is None:
        raise CleftError(
            "cleft.cleft_test is not available in this build of cleft (the native clefting "
            "test); pass runner=... to sweep, or install a build that has it"
        )
    return fn


def _as_row(result: Any) -> Dict[str, Any]:
    if isinstance(result, Mapping):
        return dict(result)
    for name in ("to_dict", "summary"):
        m = getattr(result, name, None)
        if callable(m):
            r = m()
            if isinstance(r, Mapping):
                return dict(r)
    if dataclasses.is_dataclass(result) and not isinstance(result, type):
        return dataclasses.asdict(result)
    return {"result": result}


def _run_point(
    runner: Optional[Callable[..., Any]],
    design: Design,
    options: Mapping[str, Any],
    errors: str,
) -> Dict[str, Any]:
    """Runs one point in a worker; module-level so every executor can pickle it."""
    fn = runner if runner is not None else _default_runner()
    if errors == "raise":
        return _as_row(fn(design, **options))
    try:
        return _as_row(fn(design, **options))
    except Exception as e:  # recorded, the sweep goes on
        return {"error": f"{type(e).__name__}: {e}"}


def sweep(
    base_design: Union[str, Path, Mapping[str, Any]],
    grid: Grid,
    executor: Any = None,
    runner: Optional[Callable[..., Any]] = None,
    *,
    options: Optional[Mapping[str, Any]] = None,
    strict: bool = True,
    errors: str = "raise",
    as_frame: bool = False,
    max_workers: Optional[int] = None,
    progress: Optional[Callable[[int, int], None]] = None,
):
    """Run ``runner`` (default: the clefting test) once per grid point; see the module docs.

    ``options`` are passed to every call as keyword arguments. ``progress(done, total)`` is
    called as points finish (in grid order). Returns a list of row dicts in grid order, or a
    pandas DataFrame with ``as_frame=True``.
    """
    if errors not in ("raise", "record"):
        raise InputError(f"is {errors!r}; use 'raise' or 'record'", field="errors")
    base = load_design(base_design)
    points = grid_points(grid)
    designs = [apply_overrides(base, p, strict=strict) for p in points]
    if runner is None:
        _default_runner()  # fail now, with a clear message, rather than in every worker
    opts = dict(options or {})
    if as_frame:
        try:
            import pandas  # noqa: F401
        except ModuleNotFoundError:
            raise CleftError("as_frame=True needs pandas: pip install pandas") from None

    own = executor is None
    if own:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        executor = ProcessPoolExecutor(
            max_workers=max_workers,
            mp_context=multiprocessing.get_context("spawn"),
            initializer=_single_threaded_worker,
        )
    elif not callable(getattr(executor, "submit", None)):
        raise InputError(
            f"a {type(executor).__name__} has no submit(); pass a concurrent.futures executor "
            "or a dask.distributed Client",
            field="executor",
        )
    try:
        futures = [executor.submit(_run_point, runner, d, opts, errors) for d in designs]
        rows = []
        for i, (p, fut) in enumerate(zip(points, futures)):
            row: Dict[str, Any] = dict(p)
            row["point"] = i
            row.update(fut.result())
            rows.append(row)
            if progress is not None:
                progress(i + 1, len(points))
    finally:
        if own:
            executor.shutdown(wait=True, cancel_futures=True)
    if as_frame:
        import pandas as pd

        return pd.DataFrame(rows)
    return rows

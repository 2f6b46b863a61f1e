"""cleft.sweep: grids, overrides, design files and the executors (local processes, Dask).

The runner used here is a real but cheap function (Farley's CF and Calladine's parameter from
cleft.analysis, evaluated on the swept design), so these tests prove the sweep machinery —
grid expansion, overrides, pickling to other processes, result order and tables — against
REFERENCE.md values. `test_clefting_sweep_on_dask_local_cluster` then sweeps the real clefting
test (`cleft.cleft_test`, the default runner) of the coarse test balloon on a Dask LocalCluster.
"""

import os
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

import cleft
from cleft import analysis
from cleft.errors import CleftError, InputError
from cleft.sweep import apply_overrides, grid_points, load_design
from cleft.sweep import sweep as run_sweep

DESIGNS = Path(__file__).resolve().parents[3] / "data" / "designs"
DESIGN = DESIGNS / "nasa-b1.toml"
# A design dict in the layout of data/designs/*.toml, with a list to test index paths.
BASE = {
    "name": "test-design",
    "lobes": 280,
    "pattern": {"kind": "constant-angle", "alpha_eq_deg": 35.7},
    "film": {"youngs_modulus_pa": 2.5e8, "layers_m": [2.0e-5, 3.8e-5]},
}


def farley_runner(design, extra=0.0):
    """Closed-form criteria of the design, plus the pid of the process that ran it."""
    n, a = design["lobes"], design["pattern"]["alpha_eq_deg"]
    return {
        "CF": analysis.farley_cf(n, a, degrees=True) + extra,
        "calladine": analysis.calladine(n, a, degrees=True),
        "pid": os.getpid(),
        "rayon_threads": os.environ.get("RAYON_NUM_THREADS"),
    }


def failing_runner(design):
    if design["lobes"] == 200:
        raise cleft.DivergedError("non-finite position at node 7")
    return {"ok": True}


def test_grid_points_cartesian_product_last_key_fastest():
    pts = grid_points({"a": [1, 2], "b.c": ["x", "y", "z"]})
    assert len(pts) == 6
    assert pts[0] == {"a": 1, "b.c": "x"} and pts[1] == {"a": 1, "b.c": "y"}
    assert pts[-1] == {"a": 2, "b.c": "z"}
    assert grid_points([{"a": 1}, {"a": 5, "b": 2}]) == [{"a": 1}, {"a": 5, "b": 2}]
    with pytest.raises(InputError, match="grid.a"):
        grid_points({"a": []})
    with pytest.raises(InputError, match="list"):
        grid_points({"a": 3})


def test_apply_overrides_by_dotted_path():
    d = apply_overrides(BASE, {"lobes": 200, "film.layers_m.1": 2.5e-5})
    assert d["lobes"] == 200 and d["film"]["layers_m"] == [2.0e-5, 2.5e-5]
    assert BASE["lobes"] == 280 and BASE["film"]["layers_m"] == [2.0e-5, 3.8e-5]  # untouched
    with pytest.raises(InputError, match="pattern.alpha_deg") as e:
        apply_overrides(BASE, {"pattern.alpha_deg": 3})
    assert "alpha_eq_deg" in str(e.value)  # lists what exists
    with pytest.raises(InputError, match="film.layers_m.5"):
        apply_overrides(BASE, {"film.layers_m.5": 1.0})
    with pytest.raises(InputError, match="not a table"):
        apply_overrides(BASE, {"name.x": 1})
    assert apply_overrides(BASE, {"new.deep.key": 1}, strict=False)["new"]["deep"]["key"] == 1


def test_load_design_from_toml(tmp_path):
    p = tmp_path / "d.toml"
    p.write_text('name = "t"\nlobes = 280\n[pattern]\nalpha_eq_deg = 35.7\n')
    d = load_design(p)
    assert d == {"name": "t", "lobes": 280, "pattern": {"alpha_eq_deg": 35.7}}
    bad = tmp_path / "bad.toml"
    bad.write_text("[lobes\nn = 1\n")
    with pytest.raises(InputError, match="bad.toml"):
        load_design(bad)
    with pytest.raises(InputError, match="nope.toml"):
        load_design(tmp_path / "nope.toml")
    rows = run_sweep(p, {"pattern.alpha_eq_deg": [35.7]}, ThreadPoolExecutor(1), farley_runner)
    assert rows[0]["CF"] == pytest.approx(34.965, rel=1e-4)  # REFERENCE: Farley CF, n=280, 35.7°


def test_sweep_of_a_bundled_design_file():
    # nasa-b1 (200 lobes, CA 98.1°) and the same design at 55° and 1.8°: REFERENCE Calladine.
    rows = run_sweep(DESIGN, {"pattern.alpha_eq_deg": [98.1, 55.0, 1.8]}, ThreadPoolExecutor(2),
                     farley_runner)
    got = [r["calladine"] for r in rows]
    assert got == pytest.approx([767.0, 181.0, 0.035], rel=1e-2)
    assert rows[0]["pattern.alpha_eq_deg"] == 98.1


def test_sweep_default_process_pool_order_and_values():
    grid = {"lobes": [200, 280], "pattern.alpha_eq_deg": [55.0, 35.7]}
    rows = run_sweep(BASE, grid, runner=farley_runner, options={"extra": 0.0}, max_workers=2)
    assert [(r["lobes"], r["pattern.alpha_eq_deg"]) for r in rows] == [
        (200, 55.0), (200, 35.7), (280, 55.0), (280, 35.7)
    ]
    assert [r["point"] for r in rows] == [0, 1, 2, 3]
    assert rows[3]["CF"] == pytest.approx(34.965, rel=1e-4)  # REFERENCE Farley CF
    assert rows[0]["calladine"] == pytest.approx(181.0, rel=1e-2)  # REFERENCE Calladine n=200, 55°
    assert all(r["pid"] != os.getpid() for r in rows)  # ran in other processes
    # one rayon thread per worker unless the caller chose otherwise (sweep's module docs)
    assert all(r["rayon_threads"] == os.environ.get("RAYON_NUM_THREADS", "1") for r in rows)


# Run in a fresh interpreter with a time limit, so that a hang fails instead of blocking pytest.
_AFTER_THE_SOLVER = """
import sys, cleft
d = sys.argv[1]
direct = cleft.inflate(d, resolution="12x2").summary  # the solver (and rayon's pool) runs here first
rows = cleft.sweep(d, {"test_load.dp_bottom_pa": [10.0]}, runner=cleft.inflate,
                   options={"resolution": "12x2"}, max_workers=1)
assert rows[0]["volume_m3"] == direct["volume_m3"], (rows[0]["volume_m3"], direct["volume_m3"])
print("ok")
"""


def test_default_pool_works_after_the_solver_ran_in_this_process():
    # A forked worker of a process whose rayon pool is running inherits the pool without its
    # threads and waits forever; the default pool spawns its workers instead.
    import signal
    import subprocess
    import sys

    p = subprocess.Popen([sys.executable, "-c", _AFTER_THE_SOLVER, str(DESIGNS / "test-48.toml")],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         start_new_session=True)
    try:
        out, err = p.communicate(timeout=120)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)  # the script and its pool's worker
        p.communicate()
        pytest.fail("the sweep's default process pool hung after the solver had run in the parent")
    assert p.returncode == 0 and out.strip() == "ok", err


def test_sweep_errors_recorded_or_raised():
    grid = [{"lobes": 280}, {"lobes": 200}]
    rows = run_sweep(BASE, grid, ThreadPoolExecutor(2), failing_runner, errors="record")
    assert rows[0]["ok"] is True and "error" not in rows[0]
    assert rows[1]["error"] == "DivergedError: non-finite position at node 7"
    with pytest.raises(cleft.DivergedError):
        run_sweep(BASE, grid, ThreadPoolExecutor(2), failing_runner)
    with pytest.raises(InputError, match="submit"):
        run_sweep(BASE, grid, executor=object(), runner=failing_runner)


def test_default_runner_is_resolved_lazily():
    if hasattr(cleft, "cleft_test"):
        pytest.skip("the native clefting test exists; covered by the real sweep test")
    with pytest.raises(CleftError, match="cleft_test is not available"):
        run_sweep(BASE, {"lobes": [200]}, ThreadPoolExecutor(1))


def test_sweep_on_dask_local_cluster():
    """A 3-point sweep of a cheap runner on a Dask LocalCluster with two worker processes (the
    machinery: shipping a test-module runner by value, order, the pandas table)."""
    distributed = pytest.importorskip("distributed")
    pd = pytest.importorskip("pandas")
    import sys

    import cloudpickle

    # The workers are fresh interpreters that cannot import this test module: ship its
    # functions by value.
    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    try:
        with distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster, distributed.Client(cluster) as client:
            grid = [
                {"lobes": 280, "pattern.alpha_eq_deg": 35.7},
                {"lobes": 200, "pattern.alpha_eq_deg": 98.1},
                {"lobes": 200, "pattern.alpha_eq_deg": 1.8},
            ]
            df = run_sweep(BASE, grid, client, farley_runner, as_frame=True)
    finally:
        cloudpickle.unregister_pickle_by_value(sys.modules[__name__])
    assert isinstance(df, pd.DataFrame) and len(df) == 3
    assert df.loc[0, "CF"] == pytest.approx(34.965, rel=1e-4)
    assert df.loc[1, "calladine"] == pytest.approx(767.0, rel=1e-2)
    assert df.loc[2, "calladine"] == pytest.approx(0.035, rel=1e-2)
    assert (df["pid"] != os.getpid()).all()
    # Independent of the executor: the same as computing each point directly.
    for i, p in enumerate(grid):
        cf = analysis.farley_cf(p["lobes"], p["pattern.alpha_eq_deg"], degrees=True)
        assert df.loc[i, "CF"] == cf


def _without_wall_time(summary):
    """A clefting-test summary without its wall-clock times (top level, per step, and the
    element and contact stages' seconds per step), the only fields that may differ between two
    runs of the same case."""
    out = {k: v for k, v in summary.items() if k != "wall_s"}
    out["steps"] = []
    for st in summary["steps"]:
        step = {k: v for k, v in st.items() if k not in ("wall_s", "element_force_s")}
        if "contact" in step:
            step["contact"] = {k: v for k, v in step["contact"].items() if k not in ("time_s", "broad_s")}
        out["steps"].append(step)
    return out


def test_clefting_sweep_on_dask_local_cluster():
    """Issue 7 item 4: a 3-point sweep of the real clefting test (the default runner,
    ``cleft.cleft_test``) of the coarse test balloon (test-48 at 12x2, the mesh of
    conftest.test48_cleft) on a Dask LocalCluster of two single-threaded worker processes.

    Each worker gets RAYON_NUM_THREADS=1: with the default (one rayon thread per core) two
    workers on a 2-core machine run four busy threads on two cores and a point takes several
    times longer. The solver's parallel sums give the same bits for any thread count, so the
    direct call below (in this process, default thread count) must reproduce a worker's result
    exactly.
    """
    distributed = pytest.importorskip("distributed")
    design = DESIGNS / "test-48.toml"
    dps = [10.0, 11.0, 12.0]  # Pa, test_load.dp_bottom_pa (the design's own value is 10)
    options = {"resolution": "12x2"}
    with distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        env={"RAYON_NUM_THREADS": "1"},
    ) as cluster, distributed.Client(cluster) as client:
        threads = client.run(lambda: os.environ.get("RAYON_NUM_THREADS"))
        assert sorted(threads.values()) == ["1", "1"]
        rows = run_sweep(design, {"test_load.dp_bottom_pa": dps}, client, options=options)
    assert [r["test_load.dp_bottom_pa"] for r in rows] == dps
    assert [r["point"] for r in rows] == [0, 1, 2]
    for r in rows:
        assert r["converged"] is True and r["design"] == "test-48"
        # CF6 is the percentage volume change of the clefting test (PHYSICS.md §10),
        # recomputed from the two volumes the row reports, and the verdict its 0.8 threshold
        assert r["CF6"] == pytest.approx((r["V_cleft_m3"] / r["V_sym_m3"] - 1) * 100, rel=1e-9, abs=1e-12)
        assert r["clefted"] == (r["CF6"] > 0.8)
        # the flat-facet test balloon deploys: a flat facet (α = θ) has no lobe to fold into a
        # cleft and redeploys (PROCEDURES.md §4); even the lobed nasa-b4 only reaches CF6 0.008
        # (REFERENCE.md)
        assert r["CF6"] < 0.8 and r["clefted"] is False
    # more pressure stretches the film: the symmetric volume grows with Δp_D
    v_sym = [r["V_sym_m3"] for r in rows]
    assert v_sym[0] < v_sym[1] < v_sym[2]
    # determinism across processes and thread counts: the last point again, directly, with the
    # pressure as an argument instead of a design override
    direct = cleft.cleft_test(design, dp_bottom=dps[-1], **options).summary
    row = {k: v for k, v in rows[-1].items() if k not in ("test_load.dp_bottom_pa", "point")}
    assert _without_wall_time(row) == _without_wall_time(direct)

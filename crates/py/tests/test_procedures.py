"""cleft.shear through the native module: the Wong–Pellegrino reference value, the progress
callback, exceptions out of the callback, bad input, arrays handed over without copies.

Reference (REFERENCE.md, "Membrane in shear"): the exact tension-field major PK2 stress for
δx = 3 mm on H = 128 mm, E = 3530 MPa is E·ε1 with ε1 = γ²/4 + √(γ⁴/16 + γ²/4), γ = δx/H:
41.855 MPa — computed here independently of the solver.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import cleft

# Coarse meshes: each run takes well under a second in the test build.
COARSE = 600


def exact_sigma1_mpa() -> float:
    young, h, dx = 3530.0, 0.128, 3e-3
    g = dx / h
    e1 = g * g / 4 + math.sqrt(g**4 / 16 + g * g / 4)
    return young * e1


def test_exact_value_is_the_reference():
    assert exact_sigma1_mpa() == pytest.approx(41.855, abs=5e-4)


@pytest.mark.parametrize("method", ["quasi-static", "explicit"])
def test_isotropic_shear_sigma1_matches_tension_field(method):
    r = cleft.shear("isotropic", method=method, triangles=COARSE)
    s = r.summary
    assert s["stress_measure"] == "PK2"
    assert s["sigma1_mid_MPa"] == pytest.approx(exact_sigma1_mpa(), rel=5e-3)
    assert s["sigma1_exact_MPa"] == pytest.approx(41.855, abs=5e-4)
    # the tension field: wrinkle direction 45° ± 1° (REFERENCE.md), no compression
    assert s["wrinkle_angle_mid_deg"] == pytest.approx(45.0, abs=1.0)
    assert s["sigma2_min_MPa"] >= -1e-3 * s["sigma1_mid_MPa"]
    # strain energy within the bounds of REFERENCE.md
    assert 195.5 <= s["strain_energy_mJ"] <= 294.7
    # a sheet in plane shear does not fold onto itself
    assert s["intersections"] == 0


def test_result_arrays():
    r = cleft.shear(triangles=COARSE)
    m = r.summary["n_triangles"]
    n = r.positions.shape[0]
    assert r.positions.shape == (n, 3) and r.reference_positions.shape == (n, 3)
    assert r.triangles.shape == (m, 3) and r.triangles.dtype == np.uint32
    assert r.triangles.max() == n - 1
    assert r.stress_pk2.shape == (m, 3) and r.principal_pk2.shape == (m, 2)
    assert r.stress_cauchy_local.shape == (m, 3)
    assert r.state.shape == (m,) and r.state.dtype == np.uint8
    assert np.bincount(r.state, minlength=3).tolist() == [
        r.summary["n_taut"],
        r.summary["n_wrinkled"],
        r.summary["n_slack"],
    ]
    # the top edge moved by δx = 3 mm in +x (its prescribed motion), the bottom edge not at all
    y0 = r.reference_positions[:, 1]
    u = r.positions - r.reference_positions
    top, bottom = np.isclose(y0, 0.128), np.isclose(y0, 0.0)
    assert np.allclose(u[top, 0], 3e-3, rtol=0, atol=1e-12)
    assert np.allclose(u[bottom], 0.0, atol=1e-15)
    # principal PK2 values are the eigenvalues of (S11, S22, S12)
    s11, s22, s12 = r.stress_pk2.T
    c, rad = 0.5 * (s11 + s22), np.hypot(0.5 * (s11 - s22), s12)
    assert np.allclose(r.principal_pk2[:, 0], c + rad, rtol=1e-12, atol=1e-6)
    # the arrays are Rust buffers handed to numpy (owned by a Rust container, not copied)
    for a in (r.positions, r.stress_pk2, r.state, r.history["shear_force"]):
        assert not a.flags["OWNDATA"] and a.base is not None
        assert type(a.base).__name__ == "PySliceContainer"
    # one history sample per frame, ending at the final force
    assert r.history["shear_force"][-1] == pytest.approx(r.summary["shear_force_N"], rel=1e-9)
    assert set(r.segments["strain_energy"]) == {"ramp", "hold"}
    assert [c["name"] for c in r.corners] == ["bottom-left", "bottom-right", "top-right", "top-left"]
    assert r.to_dict() == r.summary and r.to_dict() is not r.summary


def _isotropic_energies(x0, x, tris, young, nu, thickness):
    """Green strain of each triangle from its flat reference corners ``x0`` (z = 0) and current
    corners ``x``, and its strain energy under the mixed Miller–Hedgepeth law (PHYSICS.md §3):
    slack when ε1 ≤ 0, wrinkled (uniaxial, ½·E·ε1²) when σ2 = E(ε2 + ν ε1)/(1 − ν²) ≤ 0, taut
    (plane stress) otherwise; times t·A0. Returns (energy J, trace, determinant of E)."""
    d = np.stack([x0[tris[:, 1], :2] - x0[tris[:, 0], :2], x0[tris[:, 2], :2] - x0[tris[:, 0], :2]], axis=2)
    dx = np.stack([x[tris[:, 1]] - x[tris[:, 0]], x[tris[:, 2]] - x[tris[:, 0]]], axis=2)
    f = dx @ np.linalg.inv(d)
    e = 0.5 * (np.transpose(f, (0, 2, 1)) @ f - np.eye(2))
    e2, e1 = np.linalg.eigvalsh(e).T
    taut = (e1 > 0) & (e2 + nu * e1 > 0)
    wrinkled = (e1 > 0) & ~taut
    w = np.where(taut, young / (2 * (1 - nu * nu)) * (e1**2 + e2**2 + 2 * nu * e1 * e2), 0.0)
    w = np.where(wrinkled, 0.5 * young * e1**2, w)
    area0 = 0.5 * np.abs(np.linalg.det(d))
    return w * thickness * area0, e[:, 0, 0] + e[:, 1, 1], np.linalg.det(e), area0


def test_shear_vtu_carries_each_cells_strain_energy_and_green_strain(tmp_path):
    """The VTU cell fields `strain_energy` (J), `strain_energy_density` (J/m² of reference
    area) and `green_strain` (E11, E22, γ12) against a recomputation here from the positions and
    the flat reference sheet with the isotropic law of the Wong–Pellegrino sheet (E = 3530 MPa,
    ν = 0.33, t = 25 µm): per cell, summing to the summary's strain energy, and in the central
    tension field near the exact density t·E·ε1²/2 (ε1 of REFERENCE.md's simple shear)."""
    import meshio

    r = cleft.shear(triangles=COARSE, out=tmp_path)
    m = meshio.read(sorted(tmp_path.glob("shear_*.vtu"))[-1])
    np.testing.assert_allclose(m.points, r.positions, rtol=0, atol=1e-12)
    tris = m.cells_dict["triangle"]
    w, tr, det, area0 = _isotropic_energies(r.reference_positions, m.points, tris, 3530e6, 0.33, 25e-6)
    (cell_w,) = m.cell_data["strain_energy"]
    np.testing.assert_allclose(cell_w, w, rtol=1e-9, atol=1e-12 * w.max())
    assert cell_w.sum() * 1e3 == pytest.approx(r.summary["strain_energy_mJ"], rel=1e-9)
    (density,) = m.cell_data["strain_energy_density"]
    np.testing.assert_allclose(density, w / area0, rtol=1e-9, atol=1e-12 * (w / area0).max())
    # the same density handed to numpy with the result
    np.testing.assert_array_equal(r.strain_energy_density, density)
    # the strain in the element's own frame: compare the invariants (γ12 = 2·E12)
    (g,) = m.cell_data["green_strain"]
    np.testing.assert_allclose(g[:, 0] + g[:, 1], tr, rtol=0, atol=1e-12)
    np.testing.assert_allclose(g[:, 0] * g[:, 1] - 0.25 * g[:, 2] ** 2, det, rtol=0, atol=1e-14)
    # central third of the mid-height band: the uniform tension field
    c = r.reference_positions[tris].mean(axis=1)
    mid = (np.abs(c[:, 0] - 0.19) < 0.38 / 6) & (np.abs(c[:, 1] - 0.064) < 0.128 / 6)
    e1 = exact_sigma1_mpa() / 3530.0
    assert np.median(density[mid]) == pytest.approx(0.5 * 3530e6 * e1**2 * 25e-6, rel=1e-2)


def test_progress_callback_is_called():
    seen = []
    r = cleft.shear(triangles=COARSE, method="explicit", progress=seen.append)
    assert len(seen) == r.progress_calls > 10
    keys = {"event", "step", "step_index", "method", "iteration", "fraction", "time",
            "residual", "strain_energy", "kinetic_energy"}
    assert all(set(d) == keys for d in seen)
    assert [d["step"] for d in seen if d["event"] == "step_start"] == ["ramp", "hold"]
    ends = [d for d in seen if d["event"] == "step_end"]
    assert [d["time"] for d in ends] == pytest.approx([2.5, 5.0])
    assert all(0.0 <= d["fraction"] <= 1.0 for d in seen)
    # time advances monotonically through the run
    times = [d["time"] for d in seen]
    assert all(b >= a for a, b in zip(times, times[1:]))
    assert ends[-1]["strain_energy"] == pytest.approx(r.summary["strain_energy_mJ"] / 1e3, rel=1e-9)


def test_exception_in_callback_propagates():
    class Boom(RuntimeError):
        pass

    calls = []

    def cb(d):
        calls.append(d)
        if d["event"] == "progress" and d["iteration"] > 0:
            raise Boom("stop here")

    with pytest.raises(Boom, match="stop here"):
        cleft.shear(triangles=COARSE, method="explicit", progress=cb)
    # the solver stopped at its next check: the callback was not called again
    assert calls[-1]["event"] == "progress"
    assert sum(1 for d in calls if d["event"] == "progress" and d["iteration"] > 0) == 1


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"triangles": 0}, "triangles"),
        ({"triangles": -5}, "triangles"),
        ({"material": "steel"}, "material"),
        ({"method": "implicit"}, "method"),
        ({"material": "sf420", "test": "z"}, "test"),
        ({"material": "sf420", "increments": 7}, "increments"),
    ],
)
def test_bad_input_raises_input_error_naming_the_field(kwargs, field):
    with pytest.raises(cleft.InputError) as ei:
        cleft.shear(**kwargs)
    e = ei.value
    assert isinstance(e, ValueError) and isinstance(e, cleft.CleftError)
    assert e.field == field
    assert f"`{field}`" in str(e)


def test_bad_tests_file_names_the_file(tmp_path):
    p = tmp_path / "tests.csv"
    p.write_text("test,direction,delta_x_mm,temperature_K,t_L_s,t_C_s,t_U_s\nb,Q,3,300,1,1,\n")
    with pytest.raises(cleft.InputError) as ei:
        cleft.shear("sf420", test="b", triangles=16, tests_file=p)
    assert ei.value.path == str(p)
    assert "direction" in str(ei.value)


# --- symmetric inflation -------------------------------------------------------------------

DESIGNS = Path(__file__).resolve().parents[3] / "data" / "designs"


def _closed_volume(x: np.ndarray, tris: np.ndarray) -> float:
    """Volume enclosed by the hull triangles plus a fan over each open boundary loop (the fitting
    rims), by the divergence theorem: V = Σ (a·(b×c))/6 — independent of the solver's measure."""
    edges: dict = {}
    for t in tris:
        for a, b in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])):
            edges[(a, b)] = edges.get((a, b), 0) + 1
    boundary = {(a, b) for (a, b) in edges if (b, a) not in edges}
    nxt = {b: a for (a, b) in boundary}  # walk the holes in the closing direction
    caps = []
    seen: set = set()
    for start in nxt:
        if start in seen:
            continue
        loop, n = [], start
        while n not in seen:
            seen.add(n)
            loop.append(n)
            n = nxt[n]
        c = x[loop].mean(axis=0)
        caps += [(c, x[loop[i]], x[loop[(i + 1) % len(loop)]]) for i in range(len(loop))]
    a, b, c = x[tris[:, 0]], x[tris[:, 1]], x[tris[:, 2]]
    v = np.einsum("ij,ij->i", a, np.cross(b, c)).sum()
    v += sum(float(np.dot(p, np.cross(q, r))) for p, q, r in caps)
    return abs(v) / 6.0


def test_inflate_nasa_b1_sector_matches_reference_volume_and_energy():
    # REFERENCE.md, 27 m balloons: nasa-b1 symmetric volume 6876 m³ (1.5%), strain energy
    # 45.84 J (25%); tendon force ≈ 32 N at the equator (independent model)
    r = cleft.inflate(DESIGNS / "nasa-b1.toml", resolution="coarse", symmetry="sector")
    s = r.summary
    assert s["converged"] is True and s["symmetry"] == "sector" and s["resolution"] == "34x2"
    assert [st["name"] for st in s["steps"]] == ["uniform pressure", "gradient and gravity"]
    assert s["volume_m3"] == pytest.approx(6876.0, rel=0.015)
    assert s["strain_energy_J"] == pytest.approx(45.84, rel=0.25)
    assert s["equator_tendon_force_N"] == pytest.approx(32.0, rel=0.3)
    # the replicated hull evaluated as a hull has the sector's energy
    assert s["strain_energy_hull_check_J"] == pytest.approx(s["strain_energy_J"], rel=1e-6)
    # the hull arrays enclose the reported volume (computed here from the arrays)
    assert r.triangles.shape == (s["n_triangles"], 3)
    assert _closed_volume(r.positions, r.triangles) == pytest.approx(s["volume_m3"], rel=1e-3)
    m = s["n_triangles"]
    assert r.state.shape == (m,) and r.stress_cauchy_local.shape == (m, 3)
    assert r.positions.shape == r.initial_positions.shape
    # 200 tendons, all in tension, the same force on every tendon (cyclic symmetry)
    assert len(r.tendon_forces) == 200
    f = np.array(r.tendon_forces)
    assert np.all(f > 0) and np.allclose(f, f[0], rtol=1e-9)
    assert r.to_dict()["design"] == "nasa-b1"


def test_inflate_design_dict_is_the_same_run_as_the_file():
    import tomllib

    path = DESIGNS / "test-48.toml"
    with open(path, "rb") as fh:
        d = tomllib.load(fh)
    a = cleft.inflate(path, resolution="12x2").summary
    b = cleft.inflate(d, resolution="12x2").summary
    strip = lambda s: {k: v for k, v in s.items() if k not in ("wall_s", "steps")}  # noqa: E731
    assert strip(a) == strip(b)
    untimed = lambda st: dict(st, wall_s=0, element_force_s=0)  # noqa: E731
    assert [untimed(x) for x in a["steps"]] == [untimed(x) for x in b["steps"]]


def test_an_inflation_run_file_starts_from_the_unstrained_hull(tmp_path):
    # Regression: a relaxation records no frame at its iteration 0, so the run file began at
    # the first step's 2 000th iteration; it now starts with the unstrained lobed hull (the
    # mesh's reference state: no strain energy) and ends with the inflated one.
    r = cleft.inflate(DESIGNS / "test-48.toml", resolution="8x2", symmetry="hull", out=tmp_path)
    run = cleft.read_run(tmp_path / "inflate.mcap")
    assert run.complete
    np.testing.assert_array_equal(run.positions[0], r.initial_positions)
    assert abs(run.energies["strain"][0]) < 1e-12 * r.summary["strain_energy_J"]
    np.testing.assert_array_equal(run.positions[-1], r.positions)


def test_inflate_progress_and_overrides():
    seen = []
    base = cleft.inflate(DESIGNS / "test-48.toml", resolution="12x2", hold=1)
    r = cleft.inflate(
        DESIGNS / "test-48.toml", resolution="12x2", dp_bottom=20.0, progress=seen.append
    )
    assert len(seen) == r.progress_calls > 0
    steps = [d["step"] for d in seen if d["event"] == "step_start"]
    assert steps == ["uniform pressure", "gradient and gravity"]
    assert [st["name"] for st in base.summary["steps"]][-1] == "hold 1"
    # a higher pressure stretches the film more: more strain energy, more volume
    assert r.summary["dp_bottom_Pa"] == 20.0
    assert r.summary["strain_energy_J"] > base.summary["strain_energy_J"]
    assert r.summary["volume_m3"] > base.summary["volume_m3"]


def _test48_dict():
    import tomllib

    with open(DESIGNS / "test-48.toml", "rb") as fh:
        return tomllib.load(fh)


@pytest.mark.parametrize(
    "change, kwargs, field",
    [
        (lambda d: d["film"].__setitem__("thickness_m", -1e-5), {}, "film.thickness_m"),
        (lambda d: d.__setitem__("lobes", 2), {}, "lobes"),
        (lambda d: d.__setitem__("fittings", {"mass_kg": -1.0}), {}, "fittings.mass_kg"),
        (lambda d: None, {"resolution": "13x2"}, "resolution"),
        (lambda d: None, {"symmetry": "quarter"}, "symmetry"),
        (lambda d: None, {"gradient": -1.0}, "gradient"),
        (lambda d: None, {"dp_bottom": float("nan")}, "dp_bottom"),
        # a uniform suction has no inflated equilibrium (core `check_dp_bottom`)
        (lambda d: None, {"dp_bottom": -1.0}, "dp_bottom"),
        (lambda d: d["test_load"].__setitem__("dp_bottom_pa", 0.0), {}, "dp_bottom"),
        (lambda d: None, {"hold": -1}, "hold"),
        (lambda d: None, {"pattern": "nope"}, None),
    ],
)
def test_inflate_bad_input_names_the_field(change, kwargs, field):
    d = _test48_dict()
    change(d)
    with pytest.raises(cleft.InputError) as ei:
        cleft.inflate(d, **{"resolution": "12x2", **kwargs})
    assert ei.value.field == field
    if field is None:  # an unknown alternative pattern: the message names it
        assert "nope" in str(ei.value)
        return
    assert field.split(".")[-1] in str(ei.value)
    if "." in field or field == "lobes":
        assert ei.value.path == "<design dict>"


@pytest.mark.parametrize(
    "change, kwargs, field, shows",
    [
        (lambda d: None, {"gravity": -1e-310}, "gravity", "-1e-310"),
        (lambda d: None, {"gradient": -1e-3}, "gradient", "-0.001"),
        (
            lambda d: d["test_load"].__setitem__("gravity_m_s2", -1e-310),
            {},
            "test_load.gravity_m_s2",
            "must be at least 0",
        ),
    ],
)
def test_a_negative_load_override_is_refused_in_a_short_message(change, kwargs, field, shows):
    # Regression: these fields were checked as `> -1e-300`, so a tiny negative value passed the
    # overrides and, in a design, the message printed the bound's 300 digits.
    d = _test48_dict()
    change(d)
    with pytest.raises(cleft.InputError) as ei:
        cleft.inflate(d, **{"resolution": "12x2", **kwargs})
    assert ei.value.field == field
    assert shows in str(ei.value)
    assert len(str(ei.value)) < 300, str(ei.value)


@pytest.mark.parametrize("run", ["inflate", "shear", "cleft_test"])
def test_an_out_folder_that_cannot_be_made_is_an_input_error_naming_out(tmp_path, run):
    # Regression: the recorder found it only after the model was built, as a CleftError.
    where = tmp_path / "a-file"
    where.write_text("a file where the folder should go")
    call = {
        "inflate": lambda: cleft.inflate(DESIGNS / "test-48.toml", resolution="8x2", out=where),
        "shear": lambda: cleft.shear(triangles=200, out=where),
        "cleft_test": lambda: cleft.cleft_test(
            DESIGNS / "test-48.toml", resolution="8x2", out=where
        ),
    }[run]
    with pytest.raises(cleft.InputError) as ei:
        call()
    assert ei.value.field == "out"
    assert ei.value.path == str(where)
    assert "is a file, not a folder" in str(ei.value)


def test_inflate_bad_design_file(tmp_path):
    with pytest.raises(cleft.InputError) as ei:
        cleft.inflate(tmp_path / "missing.toml")
    assert ei.value.path == str(tmp_path / "missing.toml")
    p = tmp_path / "typo.toml"
    text = (DESIGNS / "test-48.toml").read_text().replace("\nlobes =", "\nlobez =", 1)
    p.write_text(text)
    with pytest.raises(cleft.InputError, match="lobez"):
        cleft.inflate(p)
    with pytest.raises(cleft.InputError) as ei:
        cleft.inflate(42)  # type: ignore[arg-type]
    assert ei.value.field == "design"


# --- constraint-shift clefting test ----------------------------------------------------------


# `test48_cleft` (conftest.py): one 12x2 clefting test of test-48, shared with the CLI parity test


def test_cleft_test_volumes_and_cf6_from_the_arrays(test48_cleft):
    r, _, _ = test48_cleft
    s = r.summary
    assert s["converged"] is True and s["n_triangles"] == r.triangles.shape[0]
    # V_sym and V_cleft recomputed here from the node arrays (divergence theorem)
    v_sym = _closed_volume(r.symmetric_positions, r.triangles)
    v_cleft = _closed_volume(r.positions, r.triangles)
    assert v_sym == pytest.approx(s["V_sym_m3"], rel=1e-3)
    assert v_cleft == pytest.approx(s["V_cleft_m3"], rel=1e-3)
    # CF6 is the percentage volume change (PHYSICS.md §10) and the verdict its threshold 0.8
    assert s["CF6"] == pytest.approx((s["V_cleft_m3"] / s["V_sym_m3"] - 1) * 100, rel=1e-9, abs=1e-12)
    assert s["clefted"] == (s["CF6"] > 0.8)
    # the displacement fields are the end state minus the symmetric one, in cylindrical terms
    r_sym = r.symmetric_cylindrical[:, 0]
    assert np.allclose(r_sym, np.hypot(r.symmetric_positions[:, 0], r.symmetric_positions[:, 1]), rtol=0, atol=1e-3 * r_sym.max())
    assert r.dz.shape == r.dr.shape == r.dtheta.shape == (r.positions.shape[0],)
    assert np.all(np.abs(r.dtheta) <= np.pi)
    assert len(r.tendon_forces) == len(r.symmetric_tendon_forces) == len(r.tendon_stations) == 48
    # each bar's place along its tendon: increasing, within the design's tendon length s0 = 6 m
    for st, f in zip(r.tendon_stations, r.tendon_forces):
        assert st.shape == f.shape and st[0] > 0 and np.all(np.diff(st) > 0) and st[-1] < 6.0
    assert r.energy_history.shape[1] == 3 and np.all(np.diff(r.energy_history[:, 0]) >= 0)
    # one entry per clefting step (the summary's steps less the symmetric start), in order
    clefting = [st["name"] for st in s["steps"] if not st["name"].startswith("symmetric")]
    assert [name for name, _ in r.energy_steps] == clefting
    firsts = [first for _, first in r.energy_steps]
    assert firsts[0] == 0 and firsts == sorted(firsts) and firsts[-1] < len(r.energy_history)
    assert r.to_dict()["design"] == "test-48"


def test_cleft_test_progress_and_files(test48_cleft):
    r, seen, out = test48_cleft
    assert len(seen) == r.progress_calls > 0
    names = [d["step"] for d in seen if d["event"] == "step_start"]
    # the summary prefixes the inflation's steps with "symmetric: "
    assert [n.removeprefix("symmetric: ") for n in names] == [
        st["name"].removeprefix("symmetric: ") for st in r.summary["steps"]
    ]
    assert (out / "summary.json").is_file()
    import json

    assert json.loads((out / "summary.json").read_text()) == r.summary
    run = cleft.read_run(out / "cleft-test.mcap")
    assert run.complete and float(run.summary["CF6"]) == r.summary["CF6"]
    # The run file plays the cleft from the hull it starts from: its first frame is the
    # symmetric start (positions bit for bit, the summary's symmetric strain energy), its
    # last the end state.
    np.testing.assert_array_equal(run.positions[0], r.symmetric_positions)
    assert run.energies["strain"][0] == pytest.approx(r.summary["strain_energy_sym_j"], rel=1e-12)
    np.testing.assert_array_equal(run.positions[-1], r.positions)
    assert any(p.suffix == ".png" for p in r.files)


def test_cleft_test_vtu_shows_the_out_of_balance_force(test48_cleft):
    """The VTU frames carry `out_of_balance` = f_ext − f_int + reaction per node (N). At the
    converged end of the test it is far below the pressure load of a node (mean pressure ×
    film area per node) on most nodes (nodes tied to a fitting carry the fitting's share)."""
    import meshio

    r, _, out = test48_cleft
    frames = sorted(out.glob("cleft-test_*.vtu"))
    assert len(frames) >= 1
    m = meshio.read(frames[-1])
    oob = np.asarray(m.point_data["out_of_balance"])
    assert oob.shape == (len(m.points), 3)
    x = m.points
    t = next(c.data for c in m.cells if c.type == "triangle")
    area = 0.5 * np.linalg.norm(np.cross(x[t[:, 1]] - x[t[:, 0]], x[t[:, 2]] - x[t[:, 0]]), axis=1).sum()
    nodal_load = r.summary["mean_pressure_pa"] * area / len(x)
    assert r.summary["converged"]
    assert np.median(np.linalg.norm(oob, axis=1)) < 1e-4 * nodal_load


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"method": "implicit"}, "method"),
        ({"start": "quarter"}, "start"),
        ({"raise_to": float("inf")}, "raise_to"),
        ({"resolution": "3x3"}, "resolution"),
        ({"top_fitting": "loose"}, "top_fitting"),
        ({"seed_max_iterations": 0}, "seed_max_iterations"),
        # regression: a negative cap was pyo3's OverflowError, not an InputError
        ({"seed_max_iterations": -1}, "seed_max_iterations"),
        ({"contact_rule": "nearest"}, "contact_rule"),
        ({"rigid_mode_interval": -1}, "rigid_mode_interval"),
    ],
)
def test_cleft_test_bad_input(kwargs, field):
    with pytest.raises(cleft.InputError) as ei:
        cleft.cleft_test(DESIGNS / "test-48.toml", **kwargs)
    assert ei.value.field == field


def test_continue_unconverged_seed_runs_the_release_and_still_raises():
    # the seed capped at 50 iterations misses its tolerance: by default the test stops there;
    # with continue_unconverged_seed=True the release runs from the seed's shape, and the result
    # (in the DivergedError, since the test as a whole did not converge) says which part failed
    kw = dict(resolution="8x2", contact=False, seed_max_iterations=50)
    for go_on in (False, True):
        with pytest.raises(cleft.DivergedError) as ei:
            cleft.cleft_test(DESIGNS / "test-48.toml", continue_unconverged_seed=go_on, **kw)
        s = ei.value.result.summary
        names = [st["name"] for st in s["steps"]]
        seed = next(st for st in s["steps"] if st["name"] == "seed cleft")
        assert seed["iterations"] == 50 and not seed["converged"]
        assert not s["converged"] and not s["seed_converged"]
        assert s["release_converged"] == go_on
        assert any(n.startswith("release") for n in names) == go_on, names
        # the capped seed says where its residual sits; the converged steps list nothing
        spots = seed["residual_hotspots"]
        assert len(spots) == 10
        mags = [h["magnitude_n"] for h in spots]
        assert mags == sorted(mags, reverse=True) and mags[-1] > 0
        assert 0 < sum(h["share"] for h in spots) <= 1 + 1e-12
        for h in spots:
            assert h["magnitude_n"] == pytest.approx(np.linalg.norm(h["residual_n"]), rel=1e-12)
        for st in s["steps"]:
            if st["converged"]:
                assert "residual_hotspots" not in st, st["name"]
        if not go_on:
            # the test stopped at the seed: its end state is where the seed stopped, so each
            # hotspot's position is that node's row of the result's positions
            x = ei.value.result.positions
            for h in spots:
                assert list(x[h["node"]]) == h["position"], h


def test_rigid_mode_interval_reaches_the_release_steps_only():
    # every `interval`-th iteration of a release step either tries the correction (kept or
    # undone) or skips it; the symmetric start and the seed run without it and report nothing
    interval = 10
    with pytest.raises(cleft.DivergedError) as ei:
        cleft.cleft_test(
            DESIGNS / "test-48.toml",
            resolution="8x2",
            contact=False,
            seed_max_iterations=50,
            continue_unconverged_seed=True,
            rigid_mode_interval=interval,
        )
    steps = ei.value.result.summary["steps"]
    for st in steps:
        if st["name"].startswith("release"):
            rc = st["rigid_corrections"]
            assert rc["kept"] + rc["undone"] + rc["skipped"] == st["iterations"] // interval, st
        else:
            assert "rigid_corrections" not in st, st["name"]
    assert any(st["name"].startswith("release") and st["iterations"] >= interval for st in steps)


def test_cleft_test_design_dict_error():
    d = _test48_dict()
    d["tendon"]["ea_n"] = -3.0
    with pytest.raises(cleft.InputError) as ei:
        cleft.cleft_test(d)
    assert ei.value.field == "tendon.ea_n" and ei.value.path == "<design dict>"


def test_the_gil_is_released_while_the_solver_runs():
    # a pure-Python thread keeps counting while the solver steps (it could not run at all if the
    # native call held the GIL: no bytecode of the main thread executes during the solve)
    import threading

    count = [0]
    stop = threading.Event()

    def spin():
        while not stop.is_set():
            count[0] += 1

    t = threading.Thread(target=spin)
    t.start()
    try:
        before = count[0]
        cleft.shear(triangles=COARSE, method="explicit")
        during = count[0] - before
    finally:
        stop.set()
        t.join()
    assert during > 10_000

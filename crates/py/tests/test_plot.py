"""cleft.plot on synthetic data: a cylinder mesh built here, fields with known values."""

import math
import os

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from cleft import plot as cp  # noqa: E402
from cleft.errors import InputError  # noqa: E402

OUT = os.environ.get("CLEFT_PLOT_DIR")  # set to keep the PNGs for a look


def cylinder(n_theta=24, n_z=10, radius=2.0, height=5.0, theta_offset=0.0):
    """Nodes on a cylinder of radius `radius` (z from 0 to `height`), two triangles per quad,
    closed around θ (the last column connects to the first, so some triangles cross θ = ±180°)."""
    th = theta_offset + 2 * np.pi * np.arange(n_theta) / n_theta
    zs = np.linspace(0.0, height, n_z + 1)
    T, Z = np.meshgrid(th, zs)  # (n_z+1, n_theta)
    pos = np.column_stack([radius * np.cos(T).ravel(), radius * np.sin(T).ravel(), Z.ravel()])
    tris = []
    for i in range(n_z):
        for j in range(n_theta):
            a = i * n_theta + j
            b = i * n_theta + (j + 1) % n_theta
            c, d = a + n_theta, b + n_theta
            tris += [(a, b, d), (a, d, c)]
    return pos, np.array(tris)


def save(fig, tmp_path, name):
    d = OUT or str(tmp_path)
    path = os.path.join(d, name)
    fig.savefig(path, dpi=80)
    assert os.path.getsize(path) > 1000
    plt.close(fig)
    return path


def test_cylindrical_coordinates_known_points():
    pts = np.array([[1.0, 0, 0], [0, 1.0, 0], [-1.0, 0, 3.0], [0, -2.0, -1.0]])
    th, z, r = cp.cylindrical(pts)
    np.testing.assert_allclose(th, [0, math.pi / 2, math.pi, -math.pi / 2], atol=1e-15)
    np.testing.assert_allclose(z, [0, 0, 3, -1])
    np.testing.assert_allclose(r, [1, 1, 1, 2])
    # About a tilted axis through (1, 1, 1) along x: z is the x-offset, r the distance in y-z.
    th, z, r = cp.cylindrical(
        np.array([[5.0, 1.0, 3.0]]), axis_point=(1, 1, 1), axis_dir=(2, 0, 0), theta0=(0, 0, 1)
    )
    np.testing.assert_allclose([th[0], z[0], r[0]], [0.0, 4.0, 2.0], atol=1e-15)


def test_theta_z_map_element_field_mesh_method(tmp_path):
    pos, tri = cylinder()
    cen = pos[tri].mean(axis=1)
    values = cen[:, 2] * 10.0  # element field: 10·z of the centroid
    fig = cp.theta_z_map(pos, values, tri, label="σ_m (Pa)")
    ax = fig.axes[0]
    assert ax.get_xlabel() == "θ (deg)" and ax.get_ylabel() == "z (m)"
    assert ax.get_xlim() == (-180.0, 180.0)
    assert ax.get_ylim() == pytest.approx((0.0, 5.0))
    coll = ax.collections[0]
    arr = np.asarray(coll.get_array())
    # Every element drawn once, the seam-crossing ones (2 per row of quads) twice.
    assert len(arr) == len(tri) + 2 * 10
    assert arr.min() == pytest.approx(values.min()) and arr.max() == pytest.approx(values.max())
    # No drawn triangle is wider than one column of the mesh (15°): the seam is split correctly.
    widths = [np.ptp(path.vertices[:, 0]) for path in coll.get_paths()]
    assert max(widths) == pytest.approx(15.0)
    assert fig.axes[1].get_ylabel() == "σ_m (Pa)"  # colorbar
    save(fig, tmp_path, "tz_mesh.png")


def test_theta_z_map_grid_method_reproduces_linear_fields(tmp_path):
    # Nodal field f = z + 2: linear interpolation must reproduce it exactly on the grid.
    pos, tri = cylinder(n_theta=36, n_z=12)
    fig = cp.theta_z_map(pos, pos[:, 2] + 2.0, method="grid", grid=(72, 24), label="z + 2")
    mesh = fig.axes[0].collections[0]
    G = mesh.get_array().reshape(24, 72)
    zc = np.linspace(0, 5, 25)
    zc = 0.5 * (zc[1:] + zc[:-1])
    np.testing.assert_allclose(G, np.repeat((zc + 2.0)[:, None], 72, axis=1), rtol=1e-9)
    save(fig, tmp_path, "tz_grid.png")
    # Nodal cos θ, continuous across the seam thanks to the periodic padding: max error of
    # linear interpolation over a 10° chord is 1 − cos(5°) ≈ 0.0038.
    fig = cp.theta_z_map(pos, pos[:, 0] / 2.0, method="grid", grid=(72, 24))
    G = fig.axes[0].collections[0].get_array().reshape(24, 72)
    tc = np.radians(np.linspace(-180, 180, 73))
    tc = 0.5 * (tc[1:] + tc[:-1])
    assert not np.ma.is_masked(G)
    np.testing.assert_allclose(G, np.cos(tc)[None, :].repeat(24, axis=0), atol=4e-3)
    plt.close(fig)


def test_theta_z_map_scatter_element_field_at_centroids():
    pos, tri = cylinder()
    values = np.arange(len(tri), dtype=float)
    fig = cp.theta_z_map(pos, values, tri, method="scatter", label="index")
    arr = np.asarray(fig.axes[0].collections[0].get_array())
    assert arr.min() == 0 and arr.max() == len(tri) - 1
    plt.close(fig)


def test_theta_z_map_about_a_given_axis():
    # The same cylinder lying along x: about the x axis its map spans the same z range.
    pos, tri = cylinder()
    lying = pos[:, [2, 0, 1]]  # old z becomes x
    fig = cp.theta_z_map(lying, lying[:, 0], tri, axis_dir=(1, 0, 0), theta0=(0, 1, 0))
    assert fig.axes[0].get_ylim() == pytest.approx((0.0, 5.0))
    plt.close(fig)


def test_theta_z_map_bad_input():
    pos, tri = cylinder()
    with pytest.raises(InputError, match="one per node"):
        cp.theta_z_map(pos, np.zeros(7), tri)
    with pytest.raises(InputError, match="method"):
        cp.theta_z_map(pos, pos[:, 2], tri, method="contour")
    with pytest.raises(InputError, match="positions"):
        cp.theta_z_map(pos[:, :2], pos[:, 2])


def test_energy_history(tmp_path):
    t = np.linspace(0, 2, 50)
    en = {"time": t, "kinetic": 3 * np.exp(-t), "strain": 46 * (1 - np.exp(-3 * t)), "step": np.arange(50)}
    fig = cp.energy_history(en)
    ax = fig.axes[0]
    lines = ax.get_lines()
    assert [ln.get_label() for ln in lines] == ["kinetic", "strain"]
    np.testing.assert_array_equal(lines[1].get_ydata(), en["strain"])
    assert ax.get_xlabel() == "time (s)" and "J" in ax.get_ylabel()
    save(fig, tmp_path, "energy.png")
    fig = cp.energy_history(en, keys=["kinetic"], logy=True)
    assert fig.axes[0].get_yscale() == "log"
    plt.close(fig)
    # A series that is 0 throughout (a quasi-static run's kinetic energy) cannot show on a log
    # axis; the legend says so instead of listing an invisible line.
    fig = cp.energy_history({**en, "viscous": np.zeros(50)}, keys=["viscous", "strain"], logy=True)
    assert [ln.get_label() for ln in fig.axes[0].get_lines()] == ["viscous (0 throughout)", "strain"]
    plt.close(fig)
    with pytest.raises(InputError, match="time"):
        cp.energy_history({"kinetic": t})


def test_shear_curves(tmp_path):
    t = np.linspace(0, 10, 40)
    d = 1e-3 * t
    f = 50.0 * np.tanh(d / 3e-3)
    fig = cp.shear_curves(d, f, t, reference=(d[::5], f[::5]))
    a1, a2 = fig.axes
    assert a1.get_xlabel() == "shear displacement (mm)" and a1.get_ylabel() == "shear force (N)"
    assert a2.get_xlabel() == "time (s)"
    np.testing.assert_allclose(a1.get_lines()[0].get_xdata(), d * 1e3)
    np.testing.assert_allclose(a2.get_lines()[0].get_ydata(), f)
    save(fig, tmp_path, "shear.png")
    assert len(cp.shear_curves(d, f).axes) == 1
    with pytest.raises(InputError, match="force"):
        cp.shear_curves(d, f[:-1])


def test_snapshot_3d(tmp_path):
    pos, tri = cylinder()
    fig = cp.snapshot_3d(pos, tri, pos[:, 2], label="z (m)")
    ax = fig.axes[0]
    coll = ax.collections[0]
    fig.canvas.draw()
    assert len(coll.get_paths()) == len(tri)
    # Nodal field averaged to the triangles.
    np.testing.assert_allclose(np.sort(coll.get_array()), np.sort(pos[tri, 2].mean(axis=1)))
    # Equal scale on all axes: each spans the largest extent (5 m).
    for lim in (ax.get_xlim(), ax.get_ylim(), ax.get_zlim()):
        assert lim[1] - lim[0] == pytest.approx(5.0)
    save(fig, tmp_path, "snapshot.png")
    with pytest.raises(InputError, match="per triangle"):
        cp.snapshot_3d(pos, tri, np.zeros(5))


def test_snapshot_3d_colours_wrinkle_states_by_name():
    import cleft
    from matplotlib.colors import to_rgba

    pos, tri = cylinder()
    states = np.zeros(len(tri), dtype=np.int8)
    states[:10] = 1
    states[10:13] = 2
    states[13] = -1  # not recorded in this frame
    fig = cp.snapshot_3d(pos, tri, states, label="state", categories=cleft.STATE_NAMES)
    ax = fig.axes[0]
    assert len(fig.axes) == 1  # a legend, no colour bar
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert legend == ["code -1 (1)", "taut (%d)" % (len(tri) - 14), "wrinkled (10)", "slack (3)"]
    # Each face is its category's colour, shaded: a multiple k in [0.35, 1] of it.
    tab10 = plt.get_cmap("tab10").colors
    base = {0: to_rgba(tab10[0]), 1: to_rgba(tab10[1]), 2: to_rgba(tab10[2]), -1: (0.6, 0.6, 0.6, 1.0)}
    fig.canvas.draw()  # the drawn faces are depth-sorted: match each to a category
    face = ax.collections[0].get_facecolor()
    seen = {c: 0 for c in base}
    for rgba in face:
        hits = [c for c, b in base.items() if _shade_of(rgba, b) is not None]
        assert len(hits) == 1, rgba
        seen[hits[0]] += 1
    assert seen == {0: len(tri) - 14, 1: 10, 2: 3, -1: 1}
    with pytest.raises(InputError, match="one per triangle"):
        cp.snapshot_3d(pos, tri, np.zeros(len(pos), dtype=np.int8), categories=cleft.STATE_NAMES)
    with pytest.raises(InputError, match="whole-number"):
        cp.snapshot_3d(pos, tri, np.full(len(tri), 0.5), categories=cleft.STATE_NAMES)


def _shade_of(rgba, base):
    """k if rgba = (k·base rgb, alpha) with 0.35 <= k <= 1, else None."""
    k = rgba[:3].sum() / np.sum(base[:3])
    ok = 0.35 - 1e-9 <= k <= 1 + 1e-9 and np.allclose(rgba[:3], k * np.asarray(base[:3]), atol=1e-9)
    return k if ok and rgba[3] == base[3] else None


def test_snapshot_3d_shades_a_plain_hull_by_the_light():
    # A plain hull is one colour (silver) shaded by Lambert's law, k = 0.35 + 0.65 |n . l|. On
    # the cylinder every facet of column j faces radially at its middle angle
    # theta = 2 pi (j + 1/2) / 24, and the light of a view at elev 0, azim -60 comes from 30 deg
    # above and 30 deg left of the viewer: l = (0, -cos 30, sin 30), so n . l = -cos 30 sin theta.
    from matplotlib.colors import to_rgba

    pos, tri = cylinder()
    fig = cp.snapshot_3d(pos, tri, elev=0.0, azim=-60.0)
    ax = fig.axes[0]
    assert ax.get_legend() is None and len(fig.axes) == 1
    fig.canvas.draw()  # the drawn faces are depth-sorted: compare the sorted shades
    face = ax.collections[0].get_facecolor()
    k = np.array([_shade_of(f, to_rgba("silver")) for f in face], dtype=float)
    theta = 2 * np.pi * ((np.arange(len(tri)) // 2) % 24 + 0.5) / 24
    expected = 0.35 + 0.65 * np.abs(np.cos(np.pi / 6) * np.sin(theta))
    np.testing.assert_allclose(np.sort(k), np.sort(expected), atol=1e-9)


def test_theta_z_map_robust_spans_1_to_99_percent_of_the_film_area():
    pos, tri = cylinder()  # 480 triangles of equal area
    v = np.arange(1.0, len(tri) + 1)
    # 1% of the area (4.8 triangles) is reached at the 5th value, 99% (475.2) at the 476th.
    fig = cp.theta_z_map(pos, v, tri, robust=True)
    assert fig.axes[0].collections[0].get_clim() == (5.0, 476.0)
    # A hundred times the value on two triangles shrunk to slivers: by area they are beyond
    # the 99% point (min-max would reach 48 000), and an explicit vmax still wins.
    pos2 = pos.copy()
    v2 = v.copy()
    top = len(tri) - 2
    for t in (top, top + 1):
        v2[t] = 100 * len(tri)
    pos2[tri[top:, 2]] = pos2[tri[top:, 0]] + 1e-6 * (pos2[tri[top:, 2]] - pos2[tri[top:, 0]])
    lo, hi = cp.theta_z_map(pos2, v2, tri, robust=True).axes[0].collections[0].get_clim()
    assert hi < len(tri) and lo >= 1.0
    assert cp.theta_z_map(pos2, v2, tri, robust=True, vmax=7.0).axes[0].collections[0].get_clim()[1] == 7.0
    assert cp.theta_z_map(pos2, v2, tri).axes[0].collections[0].get_clim() == (1.0, 100.0 * len(tri))

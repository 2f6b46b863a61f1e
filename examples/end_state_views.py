"""Pictures of a clefting test's end states from its `end-states.pvd` VTU pair.

    python examples/end_state_views.py out/nasa-b1 docs/img/nasa-b1-12x2

reads `end-states_000000.vtu` (symmetric) and `end-states_000001.vtu` (final) from the run
folder and writes `PREFIX-final.png`: the final hull seen from the side of the cleft and from
below, each film triangle coloured by how far it moved radially (about the fitting axis of
its own fitting axis) less the median change (the whole hull fattens as it shortens): the
cleft's groove is red, the bulges beside it blue; shaded by a light at the eye. Needs meshio
and matplotlib (requirements-dev.txt).
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import meshio  # noqa: E402
import numpy as np  # noqa: E402

from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402


def film(path: Path) -> tuple[np.ndarray, np.ndarray]:
    m = meshio.read(path)
    tri = next(c.data for c in m.cells if c.type == "triangle")
    return np.asarray(m.points, dtype=float), np.asarray(tri, dtype=np.int64)


def radius(x: np.ndarray, rims: list[np.ndarray]) -> np.ndarray:
    """Distance of every node from the line through the two rim centroids."""
    a, b = x[rims[0]].mean(axis=0), x[rims[1]].mean(axis=0)
    e = (b - a) / np.linalg.norm(b - a)
    d = x - a
    return np.linalg.norm(d - np.outer(d @ e, e), axis=1)


def main(run: Path, prefix: Path) -> None:
    x0, tri = film(run / "end-states_000000.vtu")
    x1, tri1 = film(run / "end-states_000001.vtu")
    if not np.array_equal(tri, tri1):
        raise SystemExit(f"{run}: the two end states have different meshes")
    # radial displacement per node, each state's radius taken about its own fitting axis (the
    # line through the centroids of the bottom and top rims: the lowest and highest ring of
    # nodes of the symmetric state), so a bottom fitting that moved does not show as Δr
    z = x0[:, 2]
    rims = [np.abs(z - z.min()) < 1e-6 * np.ptp(z), np.abs(z - z.max()) < 1e-6 * np.ptp(z)]
    dr = radius(x1, rims) - radius(x0, rims)
    # the hull as a whole changes radius (it shortens or lengthens); colour the change relative
    # to the median so the cleft's groove (inward, red) and the bulges beside it (blue) show
    rel = dr - np.median(dr)
    worst = int(np.argmin(rel))
    azim = float(np.degrees(np.arctan2(x1[worst, 1], x1[worst, 0])))
    lim = max(float(np.abs(rel).max()), 1e-6)
    v = x1[tri]
    n = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    fig = plt.figure(figsize=(12.0, 6.0))
    views = [(5.0, azim, "facing the cleft"), (-60.0, azim, "from below")]
    for k, (elev, az, name) in enumerate(views):
        ax = fig.add_subplot(1, 2, k + 1, projection="3d")
        # Lambert shading from a light at the eye, so the groove's walls read as a shape
        e, a = np.radians(elev), np.radians(az)
        eye = np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])
        shade = 0.35 + 0.65 * np.abs(n @ eye)
        rgb = plt.get_cmap("RdBu")(0.5 + 0.5 * rel[tri].mean(axis=1) / lim)[:, :3]
        poly = Poly3DCollection(v, facecolors=rgb * shade[:, None], edgecolors="none")
        ax.add_collection3d(poly)
        lo, hi = x1.min(axis=0), x1.max(axis=0)
        c, h = (lo + hi) / 2, float((hi - lo).max()) / 2
        ax.set_xlim(c[0] - h, c[0] + h)
        ax.set_ylim(c[1] - h, c[1] + h)
        ax.set_zlim(c[2] - h, c[2] + h)
        ax.set_box_aspect((1, 1, 1))
        ax.view_init(elev=elev, azim=az)
        ax.set_axis_off()
        ax.set_title(f"{run.name}: final state, {name}")
    sm = plt.cm.ScalarMappable(cmap="RdBu", norm=plt.Normalize(-lim, lim))
    fig.colorbar(sm, ax=fig.axes, shrink=0.6, label="Δr − median Δr (m)")
    prefix.parent.mkdir(parents=True, exist_ok=True)
    out = prefix.with_name(prefix.name + "-final.png")
    fig.savefig(out, dpi=90, bbox_inches="tight")
    print(out)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    main(Path(sys.argv[1]), Path(sys.argv[2]))

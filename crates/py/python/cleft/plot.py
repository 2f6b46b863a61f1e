"""Figures of cleft results (matplotlib); every function returns a :class:`matplotlib.figure.Figure`.

* :func:`energy_history` — energy (or any) series against time.
* :func:`theta_z_map` — the hull unwrapped into the (θ, z) plane, coloured by a nodal or element
  field: the picture of a cleft (the ingested lobes show as a band where the field changes).
* :func:`shear_curves` — shear force against displacement and against time.
* :func:`snapshot_3d` — a 3-D view of one frame, triangles coloured by a field or by named
  codes such as the wrinkle states (``categories=cleft.STATE_NAMES``).

The functions take numpy arrays (as returned by :func:`cleft.read_run`), so they work on any
source of data. matplotlib is imported lazily; choose the backend as usual (``Agg`` for files).
"""

from __future__ import annotations

from typing import Any, Mapping, Optional, Sequence, Tuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import InputError

__all__ = [
    "cylindrical",
    "energy_history",
    "theta_z_map",
    "shear_curves",
    "snapshot_3d",
]


def _plt():
    import matplotlib.pyplot as plt

    return plt


def _new_axes(ax: Any, figsize: Tuple[float, float], **kw: Any):
    if ax is not None:
        return ax.figure, ax
    plt = _plt()
    fig = plt.figure(figsize=figsize, layout="constrained")
    return fig, fig.add_subplot(**kw)


def _positions(positions: ArrayLike, name: str = "positions") -> NDArray[np.float64]:
    x = np.asarray(positions, dtype=float)
    if x.ndim != 2 or x.shape[1] != 3:
        raise InputError(f"must have shape (nodes, 3), got {x.shape}", field=name)
    return x


def cylindrical(
    positions: ArrayLike,
    *,
    axis_point: ArrayLike = (0.0, 0.0, 0.0),
    axis_dir: ArrayLike = (0.0, 0.0, 1.0),
    theta0: ArrayLike = (1.0, 0.0, 0.0),
) -> Tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Cylindrical coordinates ``(θ, z, r)`` of points about an axis.

    The axis passes through ``axis_point`` along ``axis_dir`` (default: the global z axis; for a
    tilted hull use the line through the two fitting centres). ``z`` is the coordinate along the
    axis from ``axis_point``, ``r`` the distance from it and ``θ ∈ (−π, π]`` the angle measured
    from the projection of ``theta0`` on the plane normal to the axis, right-handed about the axis.
    """
    x = _positions(positions)
    e3 = np.asarray(axis_dir, dtype=float)
    if not np.linalg.norm(e3) > 0:
        raise InputError("must be a non-zero vector", field="axis_dir")
    e3 = e3 / np.linalg.norm(e3)
    ref = np.asarray(theta0, dtype=float)
    e1 = ref - np.dot(ref, e3) * e3
    if np.linalg.norm(e1) < 1e-12:  # theta0 along the axis: pick any normal direction
        e1 = np.cross(e3, [1.0, 0.0, 0.0] if abs(e3[0]) < 0.9 else [0.0, 1.0, 0.0])
    e1 = e1 / np.linalg.norm(e1)
    e2 = np.cross(e3, e1)
    d = x - np.asarray(axis_point, dtype=float)
    z = d @ e3
    a, b = d @ e1, d @ e2
    return np.arctan2(b, a), z, np.hypot(a, b)


def _series_time(series: Mapping[str, ArrayLike], time_key: Optional[str]) -> Tuple[str, np.ndarray]:
    keys = [time_key] if time_key else ["time", "t", "times"]
    for k in keys:
        if k in series:
            return k, np.asarray(series[k], dtype=float)
    raise InputError(f"no time series; expected one of {', '.join(keys)}", field="energies")


def energy_history(
    energies: Mapping[str, ArrayLike],
    *,
    keys: Optional[Sequence[str]] = None,
    time_key: Optional[str] = None,
    ax: Any = None,
    logy: bool = False,
    unit: str = "J",
):
    """Energy series against time (one line per series).

    ``energies`` maps names to equal-length 1-D arrays, one of them the time (``time``, ``t`` or
    ``times``, or ``time_key``); it is what :func:`cleft.read_run` returns as ``run.energies``.
    ``keys`` selects and orders the series (default: every other numeric series; ``step`` is
    skipped). ``logy`` draws |E| on a log axis (dissipation and kinetic energy span decades);
    a series that is 0 throughout cannot show there and is labelled so in the legend.
    """
    tk, t = _series_time(energies, time_key)
    if keys is None:
        keys = [k for k in energies if k not in (tk, "step", "steps")]
    fig, ax = _new_axes(ax, (7.0, 4.0))
    for k in keys:
        if k not in energies:
            raise InputError(f"no series named {k!r}; have {', '.join(energies)}", field="keys")
        y = np.asarray(energies[k], dtype=float)
        if y.shape != t.shape:
            raise InputError(f"has shape {y.shape}, the time has {t.shape}", field=k)
        name = k.replace("_", " ")
        if logy and y.size and np.all(y == 0):
            # Nothing to draw on a log axis (a quasi-static run has no kinetic energy): say so
            # in the legend rather than list a line that is not there.
            name += " (0 throughout)"
        ax.plot(t, np.abs(y) if logy else y, label=name)
    if logy:
        ax.set_yscale("log")
    ax.set_xlabel("time (s)")
    ax.set_ylabel(f"|energy| ({unit})" if logy else f"energy ({unit})")
    ax.set_title("Energy history")
    ax.grid(True, alpha=0.3)
    if keys:
        ax.legend(fontsize=8)
    return fig


def _seam_fixed_triangles(
    theta: NDArray[np.float64], z: NDArray[np.float64], triangles: NDArray[np.int64]
) -> Tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.int64], NDArray[np.int64]]:
    """Unwrapped triangles: corners of each triangle that straddles θ = ±π are moved by 2π so the
    triangle is whole, and such triangles are drawn twice (at +θ and shifted by −2π) so both edges
    of the map are filled. Returns per-corner (θ, z), the new connectivity and, for each drawn
    triangle, the index of the original one (to map element values)."""
    t = theta[triangles]  # (E, 3)
    span = t.max(axis=1) - t.min(axis=1)
    wrap = span > np.pi
    tt = np.where(wrap[:, None] & (t < 0.0), t + 2.0 * np.pi, t)
    zz = z[triangles]
    src = np.arange(len(triangles))
    if wrap.any():
        tt = np.vstack([tt, tt[wrap] - 2.0 * np.pi])
        zz = np.vstack([zz, zz[wrap]])
        src = np.concatenate([src, src[wrap]])
    m = len(tt)
    return tt.ravel(), zz.ravel(), np.arange(3 * m).reshape(m, 3), src


def theta_z_map(
    positions: ArrayLike,
    values: ArrayLike,
    triangles: Optional[ArrayLike] = None,
    *,
    method: str = "auto",
    axis_point: ArrayLike = (0.0, 0.0, 0.0),
    axis_dir: ArrayLike = (0.0, 0.0, 1.0),
    theta0: ArrayLike = (1.0, 0.0, 0.0),
    grid: Tuple[int, int] = (360, 120),
    label: str = "field",
    title: Optional[str] = None,
    cmap: str = "viridis",
    vmin: Optional[float] = None,
    vmax: Optional[float] = None,
    robust: bool = False,
    ax: Any = None,
):
    """The hull unwrapped into the (θ, z) plane, coloured by a nodal or element field.

    ``robust=True`` spans the colours (where ``vmin`` / ``vmax`` are not given) over 1–99% of
    the film's area instead of min–max: each triangle weighted by its area, a nodal field by
    the nodes' lumped areas (a third of each triangle round them), plain percentiles without
    ``triangles``. On a balloon the sliver triangles at the fittings carry about ten times the
    hull's stress and, by min–max, paint the rest one colour; the ``cleft cleft-test`` maps use
    the same 1–99% rule.

    ``positions`` (nodes, 3) is one frame; ``values`` has one entry per node or per triangle
    (element fields need ``triangles`` (E, 3)). θ (degrees, −180…180) and z are the cylindrical
    coordinates about the axis of :func:`cylindrical`.

    ``method``:

    * ``"mesh"`` (default when ``triangles`` are given): the mesh triangles themselves in the
      (θ, z) plane — element values flat per triangle, nodal values interpolated (Gouraud);
      triangles across the θ = ±180° seam are split so the map has no spurious band.
    * ``"scatter"``: a Delaunay triangulation of the nodes (nodal field) or of the element
      centroids (element field) in (θ, z), drawn with ``tripcolor``.
    * ``"grid"``: the same points interpolated linearly onto a regular ``grid = (n_θ, n_z)`` and
      drawn with ``pcolormesh`` (cells outside the points are blank).
    """
    x = _positions(positions)
    v = np.asarray(values, dtype=float).ravel()
    tri = None if triangles is None else np.asarray(triangles, dtype=np.int64)
    if tri is not None and (tri.ndim != 2 or tri.shape[1] != 3):
        raise InputError(f"must have shape (triangles, 3), got {tri.shape}", field="triangles")
    if tri is not None and tri.size and (tri.min() < 0 or tri.max() >= len(x)):
        raise InputError(f"refer to node {tri.max()}, but there are {len(x)} nodes", field="triangles")
    if len(v) == len(x):
        kind = "node"
    elif tri is not None and len(v) == len(tri):
        kind = "element"
    else:
        raise InputError(
            f"has {len(v)} values; need one per node ({len(x)})"
            + (f" or per triangle ({len(tri)})" if tri is not None else " (pass triangles for element fields)"),
            field="values",
        )
    if method == "auto":
        method = "mesh" if tri is not None else "scatter"
    if method not in ("mesh", "scatter", "grid"):
        raise InputError(f"is {method!r}; use 'mesh', 'scatter' or 'grid'", field="method")
    if method == "mesh" and tri is None:
        raise InputError("method 'mesh' needs the triangles", field="triangles")

    if robust and (vmin is None or vmax is None):
        lo, hi = _film_area_limits(x, v, tri, kind)
        vmin = lo if vmin is None else vmin
        vmax = hi if vmax is None else vmax
    cyl = dict(axis_point=axis_point, axis_dir=axis_dir, theta0=theta0)
    theta, z, r = cylindrical(x, **cyl)
    import matplotlib.tri as mtri

    fig, ax = _new_axes(ax, (9.0, 4.5))
    norm_kw = dict(vmin=vmin, vmax=vmax, cmap=cmap)
    if method == "mesh":
        assert tri is not None  # checked above
        tc, zc, conn, src = _seam_fixed_triangles(theta, z, tri)
        T = mtri.Triangulation(np.degrees(tc), zc, conn)
        if kind == "element":
            art = ax.tripcolor(T, facecolors=v[src], shading="flat", **norm_kw)
        else:
            art = ax.tripcolor(T, v[tri[src]].ravel(), shading="gouraud", **norm_kw)
    else:
        if kind == "element":
            assert tri is not None  # element fields need triangles (checked above)
            pt, pz, _ = cylindrical(x[tri].mean(axis=1), **cyl)
        else:
            pt, pz = theta, z
        # Periodic padding: copies of the points near the seam, shifted by ±2π, so the
        # triangulation / interpolation is continuous across θ = ±180°.
        near = np.abs(pt) > np.pi * 0.75
        pt_all = np.concatenate([pt, pt[near & (pt < 0)] + 2 * np.pi, pt[near & (pt > 0)] - 2 * np.pi])
        pz_all = np.concatenate([pz, pz[near & (pt < 0)], pz[near & (pt > 0)]])
        pv_all = np.concatenate([v, v[near & (pt < 0)], v[near & (pt > 0)]])
        # Delaunay in arc-length coordinates (θ·r_typical, z) so it sees the true aspect of
        # the surface; the triangles are then drawn in (θ in degrees, z).
        r_typ = float(np.median(r)) if np.median(r) > 0 else 1.0
        conn = mtri.Triangulation(pt_all * r_typ, pz_all).triangles
        T = mtri.Triangulation(np.degrees(pt_all), pz_all, conn)
        if method == "scatter":
            art = ax.tripcolor(T, pv_all, shading="gouraud", **norm_kw)
        else:
            nth, nz = grid
            te = np.linspace(-180.0, 180.0, nth + 1)
            ze = np.linspace(z.min(), z.max(), nz + 1)
            tcen, zcen = 0.5 * (te[1:] + te[:-1]), 0.5 * (ze[1:] + ze[:-1])
            interp = mtri.LinearTriInterpolator(T, pv_all)
            G = interp(*np.meshgrid(tcen, zcen))
            art = ax.pcolormesh(te, ze, np.ma.masked_invalid(G), shading="flat", **norm_kw)
    ax.set_xlim(-180.0, 180.0)
    ax.set_ylim(z.min(), z.max())
    ax.set_xticks(np.arange(-180, 181, 60))
    ax.set_xlabel("θ (deg)")
    ax.set_ylabel("z (m)")
    ax.set_title(title if title is not None else f"{label} ({kind} field), unwrapped θ–z map")
    fig.colorbar(art, ax=ax, label=label, extend="both" if robust else "neither")
    return fig


def _film_area_limits(
    x: NDArray[np.float64], v: NDArray[np.float64], tri: Optional[NDArray[np.int64]], kind: str
) -> Tuple[float, float]:
    """The values below which 1% and 99% of the film's area lie (:func:`theta_z_map`'s
    ``robust``): the first sorted value whose cumulative weight reaches each fraction of the
    total, as the Rust figures' ``weighted_quantile_range``."""
    if tri is None:
        w = np.ones(len(v))
    else:
        area = 0.5 * np.linalg.norm(np.cross(x[tri[:, 1]] - x[tri[:, 0]], x[tri[:, 2]] - x[tri[:, 0]]), axis=1)
        if kind == "element":
            w = area
        else:
            w = np.zeros(len(x))
            np.add.at(w, tri.ravel(), np.repeat(area / 3.0, 3))
    keep = np.isfinite(v) & np.isfinite(w) & (w > 0)
    if not keep.any():
        raise InputError("has no finite value on film of positive area to span", field="values")
    order = np.argsort(v[keep], kind="stable")
    vs, cw = v[keep][order], np.cumsum(w[keep][order])
    at = lambda q: float(vs[min(np.searchsorted(cw, q * cw[-1]), len(vs) - 1)])  # noqa: E731
    return at(0.01), at(0.99)


def shear_curves(
    displacement: ArrayLike,
    force: ArrayLike,
    time: Optional[ArrayLike] = None,
    *,
    displacement_unit: str = "mm",
    force_unit: str = "N",
    displacement_scale: float = 1e3,
    label: Optional[str] = None,
    reference: Optional[Tuple[ArrayLike, ArrayLike]] = None,
    fig: Any = None,
):
    """Shear force against displacement and, if ``time`` is given, against time (two panels).

    ``displacement`` (m, drawn × ``displacement_scale``, default mm) and ``force`` (N) are 1-D
    arrays of one length; ``reference = (displacement, force)`` adds measured points (e.g. the
    StratoFilm shear tests) to the first panel. Pass ``fig`` to add a curve to an existing figure.
    """
    d = np.asarray(displacement, dtype=float).ravel()
    f = np.asarray(force, dtype=float).ravel()
    if d.shape != f.shape:
        raise InputError(f"has {f.size} values, displacement has {d.size}", field="force")
    if time is not None:
        t = np.asarray(time, dtype=float).ravel()
        if t.shape != f.shape:
            raise InputError(f"has {t.size} values, force has {f.size}", field="time")
    plt = _plt()
    if fig is None:
        ncols = 1 if time is None else 2
        fig, axes = plt.subplots(1, ncols, figsize=(5.0 * ncols, 4.0), layout="constrained", squeeze=False)
        axes = axes[0]
    else:
        axes = fig.axes
    ax = axes[0]
    ax.plot(d * displacement_scale, f, label=label or "cleft")
    if reference is not None:
        rd, rf = (np.asarray(a, dtype=float) for a in reference)
        ax.plot(rd * displacement_scale, rf, "o", ms=3, label="reference")
    ax.set_xlabel(f"shear displacement ({displacement_unit})")
    ax.set_ylabel(f"shear force ({force_unit})")
    ax.set_title("Shear force vs displacement")
    ax.grid(True, alpha=0.3)
    if label or reference is not None:
        ax.legend(fontsize=8)
    if time is not None:
        ax2 = axes[1]
        ax2.plot(t, f, label=label or "cleft")
        ax2.set_xlabel("time (s)")
        ax2.set_ylabel(f"shear force ({force_unit})")
        ax2.set_title("Shear force vs time")
        ax2.grid(True, alpha=0.3)
    return fig


def snapshot_3d(
    positions: ArrayLike,
    triangles: ArrayLike,
    values: Optional[ArrayLike] = None,
    *,
    label: str = "field",
    title: Optional[str] = None,
    cmap: str = "viridis",
    vmin: Optional[float] = None,
    vmax: Optional[float] = None,
    elev: float = 15.0,
    azim: float = -60.0,
    edgecolor: Optional[str] = None,
    categories: Optional[Mapping[int, str]] = None,
    ax: Any = None,
):
    """A 3-D view of one frame: the film triangles as a ``Poly3DCollection``.

    ``values`` (optional) colours the triangles: one per triangle, or one per node (averaged over
    each triangle's corners); without it the hull is drawn in one colour (silver). The axes have
    equal scale in x, y, z (a balloon must look like a balloon). Plain and ``categories`` colours
    are shaded by a light above and to the left of the viewer, so the lobes and a cleft read as
    a surface; colour-mapped ``values`` are not shaded, so each face matches the colour bar.

    ``categories`` makes ``values`` integer codes, one per triangle, drawn in one colour each with
    a legend of their names instead of a colour bar: ``categories=cleft.STATE_NAMES`` shows the
    wrinkle states of ``Run.states`` as taut / wrinkled / slack (a continuous colour bar would
    suggest states between them). A code the mapping does not name (``-1``: not recorded in that
    frame) is drawn grey and listed by its number.
    """
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    x = _positions(positions)
    tri = np.asarray(triangles, dtype=np.int64)
    if tri.ndim != 2 or tri.shape[1] != 3:
        raise InputError(f"must have shape (triangles, 3), got {tri.shape}", field="triangles")
    if tri.size and (tri.min() < 0 or tri.max() >= len(x)):
        raise InputError(f"refer to node {tri.max()}, but there are {len(x)} nodes", field="triangles")
    fig, ax = _new_axes(ax, (6.5, 6.0), projection="3d")
    verts = x[tri]
    if values is not None and categories is None:
        v = np.asarray(values, dtype=float).ravel()
        if len(v) == len(x) and len(v) != len(tri):
            v = v[tri].mean(axis=1)
        elif len(v) != len(tri):
            raise InputError(
                f"has {len(v)} values; need one per triangle ({len(tri)}) or per node ({len(x)})",
                field="values",
            )
        # Edges in the face colour (unless asked for) hide the anti-aliasing seams between
        # triangles. Colour-mapped faces are not shaded, so each matches the colour bar.
        poly = Poly3DCollection(verts, linewidths=0.3)
        ax.add_collection3d(poly)
        poly.set_edgecolor(edgecolor or "face")
        poly.set_array(v)
        poly.set_cmap(cmap)
        poly.set_clim(vmin if vmin is not None else v.min(), vmax if vmax is not None else v.max())
        fig.colorbar(poly, ax=ax, shrink=0.6, label=label)
    else:
        if categories is not None:
            face, handles = _category_colours(values, categories, len(tri))
            ax.legend(handles=handles, title=label, loc="upper left")
        else:
            from matplotlib.colors import to_rgba

            face = np.tile(to_rgba("silver"), (len(tri), 1))
        # Plain and categorical colours are shaded (Lambert, light from above and left of the
        # viewer), so the shape reads as a surface and not as a flat silhouette.
        face = _shaded(face, verts, elev, azim)
        poly = Poly3DCollection(verts, facecolors=face, edgecolors=edgecolor or face, linewidths=0.3)
        ax.add_collection3d(poly)
    lo, hi = x.min(axis=0), x.max(axis=0)
    c, h = (lo + hi) / 2, max(float((hi - lo).max()) / 2, 1e-12)
    ax.set_xlim(c[0] - h, c[0] + h)
    ax.set_ylim(c[1] - h, c[1] + h)
    ax.set_zlim(c[2] - h, c[2] + h)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.view_init(elev=elev, azim=azim)
    ax.set_title(title if title is not None else f"Snapshot coloured by {label}" if values is not None else "Snapshot")
    return fig


def _category_colours(
    values: ArrayLike, categories: Mapping[int, str], n_tri: int
) -> Tuple[NDArray[np.float64], list]:
    """Face colours (n_tri, 4) of :func:`snapshot_3d` from integer codes, one per triangle, and
    legend handles naming the codes present (with their counts): named codes in the "tab10"
    colours in the mapping's order, others grey."""
    from matplotlib.patches import Patch

    if values is None:
        raise InputError("are needed when categories are given (one code per triangle)", field="values")
    raw = np.asarray(values).ravel()
    if len(raw) != n_tri:
        raise InputError(f"has {len(raw)} codes; categories need one per triangle ({n_tri})", field="values")
    f = raw.astype(float)
    if raw.size and not np.all(np.isfinite(f) & (f == np.round(f))):
        raise InputError("must be whole-number codes when categories are given", field="values")
    codes = raw.astype(np.int64)
    palette = _plt().get_cmap("tab10").colors
    colour = {int(c): palette[k % len(palette)] for k, c in enumerate(categories)}
    face = np.empty((n_tri, 4))
    handles = []
    for c in (int(c) for c in np.unique(codes)):
        rgba = (*colour.get(c, (0.6, 0.6, 0.6)), 1.0)
        face[codes == c] = rgba
        name = categories.get(c, f"code {c}")
        handles.append(Patch(facecolor=rgba, label=f"{name} ({int((codes == c).sum())})"))
    return face, handles


def _shaded(face: NDArray[np.float64], verts: NDArray[np.float64], elev: float, azim: float) -> NDArray[np.float64]:
    """``face`` (n, 4) RGBA darkened by Lambert shading, ``0.35 + 0.65·|n·l|``: ``n`` each
    triangle's unit normal, ``l`` the direction of a light 30° above and 30° to the left of the
    viewer of ``view_init(elev, azim)`` (|n·l|, so either orientation of a triangle is lit the
    same). A degenerate triangle keeps its colour."""
    n = np.cross(verts[:, 1] - verts[:, 0], verts[:, 2] - verts[:, 0])
    norm = np.linalg.norm(n, axis=1)
    e, a = np.radians(elev + 30.0), np.radians(azim - 30.0)
    light = np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])
    with np.errstate(invalid="ignore", divide="ignore"):
        lambert = np.abs(n @ light) / norm
    k = np.where(norm > 0, 0.35 + 0.65 * lambert, 1.0)
    out = face.copy()
    out[:, :3] *= k[:, None]
    return out

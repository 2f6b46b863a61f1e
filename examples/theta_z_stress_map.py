#!/usr/bin/env python3
"""θ–z map of the meridional film stress of a (clefted) hull, from a cleft run file.

The figure type of the published clefting studies: the hull unwrapped about its axis, θ across
and z up, coloured by the meridional stress; a cleft shows as a band of ingested lobes where the
stress pattern breaks. Usage:

    .venv/bin/python examples/theta_z_stress_map.py RUN.mcap [--frame -1] [--out map.png]
        [--component s11|s22|s12|sigma1|sigma2] [--method mesh|scatter|grid]
        [--axis-point X Y Z] [--axis-dir X Y Z] [--min-max]

RUN.mcap is any run file written by cleft (see docs/python.md, "Producing a run file"). Without
a clefting run at hand, the recorder's sample (a small cylinder) shows the mechanics:

    cargo run -p cleft-record --example write_sample -- out/sample
    .venv/bin/python examples/theta_z_stress_map.py out/sample/sample.mcap --out out/sample_map.png

The stress components in the file are in each triangle's local frame (docs/file-formats.md); the
solver resolves them in the meridional/hoop frame, so ``s11`` (the default) is the meridional
stress; ``sigma1``/``sigma2`` are frame-independent. The cylindrical axis is the global z
axis unless given (for a tilted clefted hull pass the line through the two fitting centres).
"""

from __future__ import annotations

import argparse
import sys

import matplotlib

matplotlib.use("Agg")

import cleft  # noqa: E402

COMPONENTS = {
    "s11": (0, "meridional stress σ11 (kPa)"),
    "s22": (1, "hoop stress σ22 (kPa)"),
    "s12": (2, "shear stress σ12 (kPa)"),
    "sigma1": (None, "major principal stress σ1 (kPa)"),
    "sigma2": (None, "minor principal stress σ2 (kPa)"),
}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run", help="cleft run file (.mcap)")
    ap.add_argument("--frame", type=int, default=-1, help="frame index (default: the last)")
    ap.add_argument("--component", choices=sorted(COMPONENTS), default="s11")
    ap.add_argument("--method", choices=["mesh", "scatter", "grid"], default="mesh")
    ap.add_argument("--axis-point", type=float, nargs=3, default=(0.0, 0.0, 0.0))
    ap.add_argument("--axis-dir", type=float, nargs=3, default=(0.0, 0.0, 1.0))
    ap.add_argument("--out", default="theta_z_stress_map.png", help="output image")
    ap.add_argument(
        "--min-max",
        action="store_true",
        help="colours over the field's min..max (default: 1-99%% of the film area, which the "
        "fittings' sliver triangles do not set)",
    )
    args = ap.parse_args(argv)

    try:
        run = cleft.read_run(args.run)
    except cleft.InputError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    if run.n_frames == 0 or run.stresses.shape[1] == 0:
        print(f"error: {args.run}: the run has no frames with film stresses", file=sys.stderr)
        return 2
    if not -run.n_frames <= args.frame < run.n_frames:
        print(f"error: --frame {args.frame}: the run has {run.n_frames} frames", file=sys.stderr)
        return 2
    col, label = COMPONENTS[args.component]
    if col is None:
        values = run.principal_stresses()[args.frame, :, 0 if args.component == "sigma1" else 1]
    else:
        values = run.stresses[args.frame, :, col]
    fig = cleft.plot.theta_z_map(
        run.positions[args.frame],
        values / 1e3,
        run.triangles,
        method=args.method,
        robust=not args.min_max,
        axis_point=args.axis_point,
        axis_dir=args.axis_dir,
        label=label,
        cmap="turbo",
        title=f"{label.split(' (')[0]}, frame {args.frame % run.n_frames} "
        f"(t = {run.times[args.frame]:.4g} s)" + ("" if run.complete else " — incomplete run"),
    )
    fig.savefig(args.out, dpi=150)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

//! PNG figures of a clefting test: unwrapped θ–z maps (θ and z of each material point in the
//! symmetric state, so the surface is unrolled the same way for every run) of the meridional
//! and hoop true stress, of the film strain energy density and of `Δr` at the end, the tendon
//! forces along the cleft seam and the seam opposite it (against the unstressed length along the
//! tendon, [`tendon_stations`](crate::measure::tendon_stations)), and the energy history of the test
//! (strain energy against iteration, one line per step from the symmetric state on).

use std::path::{Path, PathBuf};

use crate::cleft_test::procedure::CleftTest;
use crate::error::{CoreError, Result};
use crate::record::color::weighted_quantile_range;
use crate::record::figure::{HeatMap, LinePlot, Series, splat_to_grid};

fn out(e: crate::record::RecordError) -> CoreError {
    CoreError::Output(e.to_string())
}

/// Grid columns across the unrolled circumference: two per lobe half-interval of the mesh so
/// each lobe's crown and seams are resolved, between 180 and 1600.
fn grid_size(t: &CleftTest) -> (usize, usize) {
    let m = &t.balloon.mesh;
    let nx = (2 * m.lobes * 2 * m.half_lobe_intervals.max(1)).clamp(180, 1600);
    let ny = (2 * m.divisions).clamp(60, 400);
    (nx, ny)
}

fn range(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = v
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    if lo < hi {
        (lo, hi)
    } else {
        (lo - 0.5, lo + 0.5)
    }
}

/// Writes the figures into `dir`; returns their paths.
pub fn write_figures(t: &CleftTest, dir: &Path) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)
        .map_err(|e| CoreError::Output(format!("{}: {e}", dir.display())))?;
    let f = &t.fields;
    let tris = &t.balloon.mesh.triangles;
    let (nx, ny) = grid_size(t);
    let deg = 180.0 / std::f64::consts::PI;
    // element centroids in the symmetric cylindrical frame
    let (mut te, mut ze) = (
        Vec::with_capacity(tris.len()),
        Vec::with_capacity(tris.len()),
    );
    for tri in tris {
        let c: Vec<[f64; 3]> = tri.iter().map(|&n| f.cyl_sym[n as usize]).collect();
        // mean of the azimuths on the unit circle (a triangle may straddle ±180°)
        let (sx, sy) = c
            .iter()
            .fold((0.0, 0.0), |(a, b), p| (a + p[1].cos(), b + p[1].sin()));
        te.push(sy.atan2(sx) * deg);
        ze.push((c[0][2] + c[1][2] + c[2][2]) / 3.0);
    }
    let tn: Vec<f64> = f.cyl_sym.iter().map(|p| p[1] * deg).collect();
    let zn: Vec<f64> = f.cyl_sym.iter().map(|p| p[2]).collect();
    let x_range = (-180.0, 180.0);
    let y_range = range(zn.iter().copied());
    let mut paths = Vec::new();
    let mut map = |name: &str,
                   title: &str,
                   label: &str,
                   x: &[f64],
                   y: &[f64],
                   v: &[f64],
                   value_range: Option<(f64, f64)>|
     -> Result<()> {
        let grid = splat_to_grid(x, y, v, x_range, y_range, nx, ny);
        let path = dir.join(name);
        HeatMap {
            title,
            x_label: "theta (deg, symmetric state)",
            y_label: "z (m, symmetric state)",
            colorbar_label: label,
            x_range,
            y_range,
            nx,
            ny,
            values: &grid,
            value_range,
        }
        .write_png(&path)
        .map_err(out)?;
        paths.push(path);
        Ok(())
    };
    let merid: Vec<f64> = f.stress_cleft.iter().map(|s| s[0] * 1e-6).collect();
    let hoop: Vec<f64> = f.stress_cleft.iter().map(|s| s[1] * 1e-6).collect();
    // The film fields' colours span 1–99% of the film's (reference) area, not min–max: the
    // sliver triangles at the fittings carry ten times the hull's stress (a thousand times its
    // energy density) and would set the range ([`weighted_quantile_range`]); values beyond are
    // drawn in the end colours.
    let area0 = &t.balloon.model.triangles.area0;
    let mut pairs = Vec::new();
    let mut film_range = |v: &[f64]| weighted_quantile_range(v, area0, 0.01, 0.99, &mut pairs);
    let (merid_range, hoop_range) = (film_range(&merid), film_range(&hoop));
    map(
        "meridional_stress.png",
        "Meridional stress at the end",
        "MPa (1-99% of the film area)",
        &te,
        &ze,
        &merid,
        merid_range,
    )?;
    map(
        "hoop_stress.png",
        "Hoop stress at the end",
        "MPa (1-99% of the film area)",
        &te,
        &ze,
        &hoop,
        hoop_range,
    )?;
    // log10: the density spans decades (≈ 1e-3 J/m² in a symmetric hull, 1e-2–1 where a
    // cleft shears the gores); floored at 1e-6 J/m² so slack film stays on the scale.
    let log_density: Vec<f64> = f
        .energy_density_cleft
        .iter()
        .map(|d| d.max(1e-6).log10())
        .collect();
    let density_range = film_range(&log_density);
    map(
        "strain_energy_density.png",
        "Film strain energy density at the end (log10)",
        "log10 J/m^2 (1-99% of the film area)",
        &te,
        &ze,
        &log_density,
        density_range,
    )?;
    map(
        "delta_r.png",
        "Radial displacement from the symmetric state",
        "m",
        &tn,
        &zn,
        &f.displacement.dr,
        None,
    )?;

    // x: where each bar sits along its tendon (unstressed length from the bottom end, the same
    // material coordinate in both states), so the axis reads in metres at any resolution.
    fn seam<'a>(x: &'a [Vec<f64>], y: &'a [Vec<f64>], k: usize) -> (&'a [f64], &'a [f64]) {
        let (x, y) = (
            x.get(k).map_or(&[][..], |v| v),
            y.get(k).map_or(&[][..], |v| v),
        );
        let n = x.len().min(y.len());
        (&x[..n], &y[..n])
    }
    let st = &f.tendon_station_m;
    let (xc, cleft) = seam(st, &f.tendon_force_cleft, f.cleft_seam);
    let (xa, away) = seam(st, &f.tendon_force_cleft, f.away_seam);
    let (xs, sym) = seam(st, &f.tendon_force_sym, f.cleft_seam);
    let path = dir.join("tendon_forces.png");
    LinePlot {
        title: "Tendon force, bottom to top",
        x_label: "unstressed length along the tendon from the bottom fitting (m)",
        y_label: "force (N)",
        series: &[
            Series {
                label: "cleft seam",
                x: xc,
                y: cleft,
            },
            Series {
                label: "opposite seam",
                x: xa,
                y: away,
            },
            Series {
                label: "symmetric",
                x: xs,
                y: sym,
            },
        ],
    }
    .write_png(&path)
    .map_err(out)?;
    paths.push(path);

    let steps = step_series(
        &f.energy_history,
        &f.energy_steps,
        (0.0, t.summary.strain_energy_sym_j),
    );
    let series: Vec<Series<'_>> = steps
        .iter()
        .map(|(label, x, y)| Series { label, x, y })
        .collect();
    let path = dir.join("energy_history.png");
    LinePlot {
        title: "Strain energy through the test",
        x_label: "iteration, from the symmetric state",
        y_label: "strain energy (J)",
        series: &series,
    }
    .write_png(&path)
    .map_err(out)?;
    paths.push(path);
    Ok(paths)
}

/// The energy history split into one series per step (label, iterations, strain energies),
/// each starting where the one before ended (a step starts from the state the previous one
/// ended in), the first at `start` (the symmetric state, iteration 0). Steps that took no
/// iteration (a release sub-step that found the shape already settled: its one frame is the
/// state it started from) are left out.
fn step_series(
    rows: &[(u64, f64, f64)],
    steps: &[(String, usize)],
    start: (f64, f64),
) -> Vec<(String, Vec<f64>, Vec<f64>)> {
    let mut out = Vec::new();
    let mut last = start;
    for (k, (name, first)) in steps.iter().enumerate() {
        let end = steps.get(k + 1).map_or(rows.len(), |s| s.1).min(rows.len());
        let own = &rows[(*first).min(end)..end];
        if own.iter().all(|r| r.0 as f64 <= last.0) {
            continue;
        }
        let (mut x, mut y) = (vec![last.0], vec![last.1]);
        for r in own {
            x.push(r.0 as f64);
            y.push(r.1);
        }
        last = (own[own.len() - 1].0 as f64, own[own.len() - 1].1);
        out.push((name.clone(), x, y));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::step_series;

    #[test]
    fn the_energy_history_is_split_by_step_and_each_step_starts_where_the_last_ended() {
        // The last step took no iteration: its one frame is where "release 1" ended.
        let rows = [
            (10, 5.0, 0.0),
            (20, 6.0, 0.0),
            (25, 4.0, 0.0),
            (40, 3.0, 0.0),
            (40, 3.0, 0.0),
        ];
        let steps = [
            ("seed".to_string(), 0),
            ("release 1".to_string(), 2),
            ("release 2".to_string(), 4),
        ];
        let s = step_series(&rows, &steps, (0.0, 1.0));
        assert_eq!(s.len(), 2, "the step without an iteration is left out");
        assert_eq!(s[0].0, "seed");
        assert_eq!(s[0].1, [0.0, 10.0, 20.0]);
        assert_eq!(s[0].2, [1.0, 5.0, 6.0]);
        assert_eq!(s[1].0, "release 1");
        assert_eq!(s[1].1, [20.0, 25.0, 40.0]);
        assert_eq!(s[1].2, [6.0, 4.0, 3.0]);
    }
}

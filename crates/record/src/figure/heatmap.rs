//! Heat map of a field on a regular grid, with axes, ticks, title and a colour bar.

use std::path::Path;

use super::axis::{label, ticks};
use super::canvas::{BLACK, GREY, Image, px};
use crate::color::{NAN_COLOR, finite_range, map_range};
use crate::error::{RecordError, Result};

/// A field on an `nx × ny` grid covering `x_range × y_range`.
///
/// `values[iy * nx + ix]` is the cell `ix` from the left, `iy` from the bottom; NaN cells
/// are drawn grey.
#[derive(Debug, Clone, Copy)]
pub struct HeatMap<'a> {
    pub title: &'a str,
    pub x_label: &'a str,
    pub y_label: &'a str,
    pub colorbar_label: &'a str,
    pub x_range: (f64, f64),
    pub y_range: (f64, f64),
    pub nx: usize,
    pub ny: usize,
    pub values: &'a [f64],
    /// Colour range; `None` spans the finite values.
    pub value_range: Option<(f64, f64)>,
}

/// Image size and margins (pixels): room for 2×-scaled tick labels left and below, the
/// title above, the colour bar with its labels on the right.
const W: i64 = 960;
const H: i64 = 600;
const LEFT: i64 = 100;
const RIGHT: i64 = 190;
const TOP: i64 = 56;
const BOTTOM: i64 = 76;

impl HeatMap<'_> {
    /// Draws the figure.
    pub fn render(&self) -> Result<Image> {
        if self.values.len() != self.nx * self.ny || self.nx == 0 || self.ny == 0 {
            return Err(RecordError::Length {
                field: format!(
                    "HeatMap.values of \"{}\" (nx = {}, ny = {})",
                    self.title, self.nx, self.ny
                ),
                expected: self.nx * self.ny,
                got: self.values.len(),
                per: "grid cell",
            });
        }
        let (vmin, vmax) = self
            .value_range
            .or_else(|| finite_range(self.values.iter().copied()))
            .unwrap_or((0.0, 1.0));
        let mut img = Image::new(W as usize, H as usize);
        let (x0, y0, x1, y1) = (LEFT, TOP, W - RIGHT, H - BOTTOM);
        let (pw, ph) = ((x1 - x0) as f64, (y1 - y0) as f64);
        for py in y0..y1 {
            let fy = 1.0 - ((py - y0) as f64 + 0.5) / ph;
            let iy = ((fy * self.ny as f64) as usize).min(self.ny - 1);
            for pxl in x0..x1 {
                let fx = ((pxl - x0) as f64 + 0.5) / pw;
                let ix = ((fx * self.nx as f64) as usize).min(self.nx - 1);
                let v = self.values[iy * self.nx + ix];
                let c = if v.is_finite() {
                    map_range(v, vmin, vmax)
                } else {
                    NAN_COLOR
                };
                img.set(pxl, py, px(c));
            }
        }
        img.rect(x0 - 1, y0 - 1, x1, y1, BLACK);
        draw_axes(
            &mut img,
            (x0, y0, x1, y1),
            self.x_range,
            self.y_range,
            self.x_label,
            self.y_label,
        );
        draw_title(&mut img, self.title);

        // colour bar
        let (cx0, cx1) = (x1 + 30, x1 + 54);
        for py in y0..y1 {
            let u = 1.0 - (py - y0) as f64 / (ph - 1.0);
            let c = px(map_range(vmin + u * (vmax - vmin), vmin, vmax));
            for x in cx0..cx1 {
                img.set(x, py, c);
            }
        }
        img.rect(cx0 - 1, y0 - 1, cx1, y1, BLACK);
        // Widest tick label, so the bar's label can sit just right of the labels.
        let mut label_right = cx1 + 9;
        if vmax > vmin {
            let (tv, step) = ticks(vmin, vmax, 6);
            for t in tv {
                let py = y1 as f64 - 1.0 - (t - vmin) / (vmax - vmin) * (ph - 1.0);
                let py = py.round() as i64;
                img.line(
                    (cx1 as f64, py as f64),
                    (cx1 as f64 + 5.0, py as f64),
                    1,
                    BLACK,
                );
                let s = label(t, step);
                img.text(cx1 + 9, py - 7, &s, 2, BLACK);
                label_right = label_right.max(cx1 + 9 + Image::text_width(&s, 2));
            }
        } else {
            let s = label(vmin, vmin.abs().max(1.0));
            img.text(cx1 + 9, (y0 + y1) / 2 - 7, &s, 2, BLACK);
            label_right = cx1 + 9 + Image::text_width(&s, 2);
        }
        // The bar's label, rotated, 12 px right of the widest tick label (at most at the
        // image's right edge, less a 4 px border): beside the numbers it names.
        let lw = Image::text_width(self.colorbar_label, 2);
        let lx = (label_right + 12).min(W - Image::text_height(2) - 4);
        img.text_vertical(lx, (y0 + y1) / 2 - lw / 2, self.colorbar_label, 2, BLACK);
        Ok(img)
    }

    /// Draws and writes the PNG.
    pub fn write_png(&self, path: impl AsRef<Path>) -> Result<()> {
        self.render()?.write_png(path)
    }
}

/// The title, centred above the plot at 3×.
pub(super) fn draw_title(img: &mut Image, title: &str) {
    let tw = Image::text_width(title, 3);
    img.text((img.width as i64 - tw) / 2, 14, title, 3, BLACK);
}

/// Ticks, tick labels, faint grid lines and axis labels around the plot box.
pub(super) fn draw_axes(
    img: &mut Image,
    (x0, y0, x1, y1): (i64, i64, i64, i64),
    xr: (f64, f64),
    yr: (f64, f64),
    x_label: &str,
    y_label: &str,
) {
    let (pw, ph) = ((x1 - x0) as f64, (y1 - y0) as f64);
    let (xt, xs) = ticks(xr.0, xr.1, 7);
    for t in xt {
        let x = x0 as f64 + (t - xr.0) / (xr.1 - xr.0) * pw;
        img.line((x, y1 as f64), (x, y1 as f64 + 5.0), 1, BLACK);
        let s = label(t, xs);
        img.text(
            x.round() as i64 - Image::text_width(&s, 2) / 2,
            y1 + 10,
            &s,
            2,
            BLACK,
        );
    }
    let (yt, ys) = ticks(yr.0, yr.1, 6);
    // Left edge of the widest y tick label, so the axis label can sit just left of it.
    let mut labels_left = x0 - 10;
    for t in yt {
        let y = y1 as f64 - (t - yr.0) / (yr.1 - yr.0) * ph;
        img.line((x0 as f64 - 6.0, y), (x0 as f64 - 1.0, y), 1, BLACK);
        let s = label(t, ys);
        let lx = x0 - 10 - Image::text_width(&s, 2);
        img.text(lx, y.round() as i64 - 7, &s, 2, BLACK);
        labels_left = labels_left.min(lx);
    }
    let lw = Image::text_width(x_label, 2);
    img.text((x0 + x1) / 2 - lw / 2, y1 + 36, x_label, 2, BLACK);
    // The y label, rotated, 12 px left of the widest tick label (at least 4 px from the
    // image's left edge): beside the numbers it names.
    let lh = Image::text_width(y_label, 2);
    let ly = (labels_left - 12 - Image::text_height(2)).max(4);
    img.text_vertical(ly, (y0 + y1) / 2 - lh / 2, y_label, 2, BLACK);
    let _ = GREY;
}

/// Averages scattered samples `(x, y, value)` into an `nx × ny` grid over `x_range × y_range`
/// (row-major, `iy = 0` at the bottom, the layout of [`HeatMap::values`]). Empty cells are
/// filled from their filled neighbours, pass by pass (a nearest-neighbour fill), so a grid
/// finer than the mesh shows no holes; with no samples at all every cell is NaN. Samples
/// outside the ranges are ignored.
pub fn splat_to_grid(
    x: &[f64],
    y: &[f64],
    values: &[f64],
    x_range: (f64, f64),
    y_range: (f64, f64),
    nx: usize,
    ny: usize,
) -> Vec<f64> {
    let mut sum = vec![0.0; nx * ny];
    let mut cnt = vec![0u32; nx * ny];
    for ((&xi, &yi), &v) in x.iter().zip(y).zip(values) {
        if !v.is_finite() {
            continue;
        }
        let fx = (xi - x_range.0) / (x_range.1 - x_range.0);
        let fy = (yi - y_range.0) / (y_range.1 - y_range.0);
        if !(0.0..=1.0).contains(&fx) || !(0.0..=1.0).contains(&fy) {
            continue;
        }
        let ix = ((fx * nx as f64) as usize).min(nx - 1);
        let iy = ((fy * ny as f64) as usize).min(ny - 1);
        sum[iy * nx + ix] += v;
        cnt[iy * nx + ix] += 1;
    }
    let mut grid: Vec<f64> = sum
        .iter()
        .zip(&cnt)
        .map(|(s, &c)| if c > 0 { s / c as f64 } else { f64::NAN })
        .collect();
    if cnt.iter().all(|&c| c == 0) {
        return grid;
    }
    loop {
        let prev = grid.clone();
        let mut changed = false;
        for iy in 0..ny {
            for ix in 0..nx {
                if prev[iy * nx + ix].is_finite() {
                    continue;
                }
                let (mut s, mut n) = (0.0, 0);
                for (dx, dy) in [(-1i64, 0i64), (1, 0), (0, -1), (0, 1)] {
                    let (jx, jy) = (ix as i64 + dx, iy as i64 + dy);
                    if jx >= 0 && jy >= 0 && (jx as usize) < nx && (jy as usize) < ny {
                        let v = prev[jy as usize * nx + jx as usize];
                        if v.is_finite() {
                            s += v;
                            n += 1;
                        }
                    }
                }
                if n > 0 {
                    grid[iy * nx + ix] = s / n as f64;
                    changed = true;
                }
            }
        }
        if !changed {
            return grid;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Columns in `range` holding any black pixel, left to right.
    fn inked_columns(img: &Image, range: std::ops::Range<usize>) -> Vec<usize> {
        range
            .filter(|&x| (0..img.height).any(|y| img.get(x, y) == BLACK))
            .collect()
    }

    /// Widest gap between consecutive inked columns: (last column before it, first after).
    fn widest_gap(cols: &[usize]) -> (usize, usize) {
        let i = (0..cols.len() - 1)
            .max_by_key(|&i| cols[i + 1] - cols[i])
            .unwrap();
        (cols[i], cols[i + 1])
    }

    fn heat_map(values: &[f64; 2]) -> HeatMap<'_> {
        HeatMap {
            title: "t",
            x_label: "x",
            y_label: "y",
            colorbar_label: "m",
            x_range: (0.0, 1.0),
            y_range: (0.0, 1.0),
            nx: 2,
            ny: 1,
            values,
            value_range: None,
        }
    }

    /// Regression: the bar's label was drawn at the image's right edge whatever the width of
    /// the tick labels, 63 px from short labels such as "0.20". It now sits 12 px
    /// right of the widest tick label (plus the blank top rows of its glyphs), inside the image.
    #[test]
    fn colorbar_label_sits_beside_its_tick_labels() {
        let bar_right = (W - RIGHT + 54) as usize;
        for values in [[0.0, 0.2], [0.0, 1.2e6], [-3.0e-7, 1.0e-7]] {
            let img = heat_map(&values).render().unwrap();
            let cols = inked_columns(&img, bar_right + 6..img.width);
            // Tick labels start at bar_right + 9; the label is the last run of inked
            // columns, after the widest gap.
            let (ticks_end, label_start) = widest_gap(&cols);
            assert!(ticks_end > bar_right + 9, "{values:?}: no tick labels");
            let gap = label_start - ticks_end - 1;
            assert!(
                (12..=12 + Image::text_height(2) as usize / 2).contains(&gap),
                "{values:?}: {gap} px between the tick labels and the bar's label"
            );
            assert!(
                *cols.last().unwrap() < W as usize - 3,
                "{values:?}: label off the edge"
            );
        }
    }

    /// Regression: the y axis label was drawn at the image's left edge whatever the width of
    /// the tick labels, about 45 px from two-digit labels. It now sits 12 px left of the
    /// widest tick label (plus the blank top rows of its glyphs); with labels too wide for
    /// that it stays 4 px from the edge and clear of them.
    #[test]
    fn y_label_sits_beside_its_tick_labels() {
        let values = [0.0, 1.0];
        for (y_range, fits) in [
            ((0.0, 17.0), true),
            ((0.0, 2.5), true),
            ((0.0, 1.5e-3), false),
            ((-2.0e4, 4.0e4), false),
        ] {
            let img = HeatMap {
                y_range,
                ..heat_map(&values)
            }
            .render()
            .unwrap();
            // Left of the plot box's tick marks (x0 − 6).
            let cols = inked_columns(&img, 0..(LEFT - 7) as usize);
            let (label_end, ticks_start) = widest_gap(&cols);
            assert!(cols[0] >= 4, "{y_range:?}: label off the edge");
            let gap = ticks_start - label_end - 1;
            let ok = if fits {
                (12..=12 + Image::text_height(2) as usize / 2).contains(&gap)
            } else {
                gap >= 1
            };
            assert!(
                ok,
                "{y_range:?}: {gap} px between the y label and its tick labels"
            );
        }
    }
}

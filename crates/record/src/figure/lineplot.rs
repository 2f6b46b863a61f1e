//! Line plots of one or more `(x, y)` series with axes, ticks and a legend.

use std::path::Path;

use super::axis::nice_limits;
use super::canvas::{BLACK, Image, Px, WHITE};
use super::heatmap::{draw_axes, draw_title};
use crate::color::finite_range;
use crate::error::{RecordError, Result};

/// One labelled curve. Non-finite points break the line.
#[derive(Debug, Clone, Copy)]
pub struct Series<'a> {
    pub label: &'a str,
    pub x: &'a [f64],
    pub y: &'a [f64],
}

/// A line plot; the axis limits span all finite points, rounded out to nice ticks.
#[derive(Debug, Clone, Copy)]
pub struct LinePlot<'a> {
    pub title: &'a str,
    pub x_label: &'a str,
    pub y_label: &'a str,
    pub series: &'a [Series<'a>],
}

/// Line colours, in series order (the "tab10" palette).
const PALETTE: [Px; 10] = [
    [31, 119, 180],
    [255, 127, 14],
    [44, 160, 44],
    [214, 39, 40],
    [148, 103, 189],
    [140, 86, 75],
    [227, 119, 194],
    [127, 127, 127],
    [188, 189, 34],
    [23, 190, 207],
];

const W: i64 = 960;
const H: i64 = 600;
const LEFT: i64 = 130;
const RIGHT: i64 = 30;
const TOP: i64 = 56;
const BOTTOM: i64 = 76;

impl LinePlot<'_> {
    /// Draws the figure.
    pub fn render(&self) -> Result<Image> {
        for s in self.series {
            if s.x.len() != s.y.len() {
                return Err(RecordError::Length {
                    field: format!("series \"{}\" y of plot \"{}\"", s.label, self.title),
                    expected: s.x.len(),
                    got: s.y.len(),
                    per: "x value",
                });
            }
        }
        let finite_pairs = || {
            self.series.iter().flat_map(|s| {
                s.x.iter()
                    .zip(s.y)
                    .filter(|(x, y)| x.is_finite() && y.is_finite())
            })
        };
        let xr = finite_range(finite_pairs().map(|(x, _)| *x)).unwrap_or((0.0, 1.0));
        let yr = finite_range(finite_pairs().map(|(_, y)| *y)).unwrap_or((0.0, 1.0));
        let (xr, yr) = (nice_limits(xr.0, xr.1), nice_limits(yr.0, yr.1));
        let mut img = Image::new(W as usize, H as usize);
        let (x0, y0, x1, y1) = (LEFT, TOP, W - RIGHT, H - BOTTOM);
        let (pw, ph) = ((x1 - x0) as f64, (y1 - y0) as f64);
        let map = |x: f64, y: f64| {
            (
                x0 as f64 + (x - xr.0) / (xr.1 - xr.0) * pw,
                y1 as f64 - (y - yr.0) / (yr.1 - yr.0) * ph,
            )
        };
        // zero line when the y range straddles 0
        if yr.0 < 0.0 && yr.1 > 0.0 {
            let (_, yz) = map(xr.0, 0.0);
            img.line((x0 as f64, yz), (x1 as f64, yz), 1, [190, 190, 190]);
        }
        for (k, s) in self.series.iter().enumerate() {
            let c = PALETTE[k % PALETTE.len()];
            let mut prev: Option<(f64, f64)> = None;
            for (&x, &y) in s.x.iter().zip(s.y) {
                if !(x.is_finite() && y.is_finite()) {
                    prev = None;
                    continue;
                }
                let p = map(x, y);
                match prev {
                    Some(q) => img.line(q, p, 2, c),
                    None if s.x.len() == 1 => img.fill_rect(
                        p.0 as i64 - 2,
                        p.1 as i64 - 2,
                        p.0 as i64 + 3,
                        p.1 as i64 + 3,
                        c,
                    ),
                    None => {}
                }
                prev = Some(p);
            }
        }
        // clear anything drawn outside the box by thick lines, then the frame
        img.rect(x0 - 1, y0 - 1, x1, y1, BLACK);
        draw_axes(
            &mut img,
            (x0, y0, x1, y1),
            xr,
            yr,
            self.x_label,
            self.y_label,
        );
        draw_title(&mut img, self.title);

        // legend, top-right inside the box
        if !self.series.is_empty() {
            let tw = self
                .series
                .iter()
                .map(|s| Image::text_width(s.label, 2))
                .max()
                .unwrap_or(0);
            let (lw, lh) = (tw + 56, 22 * self.series.len() as i64 + 10);
            // the corner whose box covers the fewest already-drawn (non-white) pixels
            let corners = [
                (x1 - lw - 10, y0 + 10),
                (x0 + 10, y0 + 10),
                (x1 - lw - 10, y1 - lh - 10),
                (x0 + 10, y1 - lh - 10),
            ];
            let inked = |img: &Image, (cx, cy): (i64, i64)| {
                let mut n = 0usize;
                for y in cy.max(0)..(cy + lh).min(H) {
                    for x in cx.max(0)..(cx + lw).min(W) {
                        n += (img.get(x as usize, y as usize) != WHITE) as usize;
                    }
                }
                n
            };
            let (lx, ly) = corners.into_iter().min_by_key(|&c| inked(&img, c)).unwrap();
            img.fill_rect(lx, ly, lx + lw, ly + lh, WHITE);
            img.rect(lx, ly, lx + lw, ly + lh, BLACK);
            for (k, s) in self.series.iter().enumerate() {
                let c = PALETTE[k % PALETTE.len()];
                let y = ly + 12 + 22 * k as i64;
                img.line(
                    (lx as f64 + 8.0, y as f64 + 6.0),
                    (lx as f64 + 38.0, y as f64 + 6.0),
                    3,
                    c,
                );
                img.text(lx + 46, y, s.label, 2, BLACK);
            }
        }
        Ok(img)
    }

    /// Draws and writes the PNG.
    pub fn write_png(&self, path: impl AsRef<Path>) -> Result<()> {
        self.render()?.write_png(path)
    }
}

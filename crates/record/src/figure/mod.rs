//! PNG figures drawn without system fonts: heat maps of a field on a regular grid (e.g. the
//! unwrapped θ–z hull) with a colour bar, and line plots of series with a legend.
//!
//! Text uses the built-in 5×7 bitmap font ([`font`]) at 2× (titles 3×); colours use the
//! viridis map of [`crate::color`]. Figures are written through `NAME.partial`.

pub mod axis;
pub mod canvas;
pub mod font;
mod heatmap;
mod lineplot;

pub use canvas::Image;
pub use heatmap::{HeatMap, splat_to_grid};
pub use lineplot::{LinePlot, Series};

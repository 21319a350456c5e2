//! Every SVG drawing, for the commands' `--svg FILE` and the report's inline figures: plotters
//! charts (one colour per joint from `Palette99`, limits as dashed lines of the joint's colour)
//! and the hand-written orthographic views of the parallel robots.

pub mod identify;
pub mod manipulability;
pub mod parallel;
pub mod path;
pub mod plot;
pub mod shaded;
pub mod simulate;
pub mod spline;
pub mod topp;
pub mod traj;
pub mod workspace;

/// The y range of a plot of `values`: their span padded by 5 % on each side (at least 1e-9, so
/// a constant still gets a range), or −1..1 when there is no finite value.
pub fn plot_range(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .into_iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    let pad = ((hi - lo) * 0.05).max(1e-9);
    if lo.is_finite() {
        (lo - pad, hi + pad)
    } else {
        (-1.0, 1.0)
    }
}

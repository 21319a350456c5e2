//! The timing section: the hot paths timed on this machine by the code behind `arkad bench`
//! (`bench::serial::measure`, `bench::parallel::measure`), between markers so that
//! two reports can be compared outside it.

use super::html::{num, Page, Table, TIMING_BEGIN, TIMING_END};

/// Writes the section from `(key, what, ns per call)`; `iters == 0` means timing was skipped.
pub fn section(
    page: &mut Page,
    results: &[(&str, &str, f64)],
    iters: usize,
    reps: usize,
    note: Option<&str>,
) {
    page.raw(TIMING_BEGIN);
    page.section("timing", "Timing on this machine");
    if iters == 0 {
        page.note("Timing skipped (--bench-iters 0).");
    } else {
        page.p(&format!(
            "Median of {reps} timed loops of {iters} calls each (release build numbers are the meaningful ones; `arkad bench` runs longer loops). This section differs from run to run."
        ));
        page.table(&Table {
            id: "timing-table",
            caption: "ns per call",
            header: vec!["key".into(), "ns/call".into(), "what".into()],
            rows: results
                .iter()
                .map(|(k, what, v)| vec![k.to_string(), num(*v, 1), what.to_string()])
                .collect(),
        });
    }
    if let Some(n) = note {
        page.note(n);
    }
    page.end_section();
    page.raw(TIMING_END);
}

//! Progress of many experiments on standard error: only for a person at a terminal, never
//! mixed into machine-readable output.

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;

/// The cycles of one long rig run, with the last cycle's peak force; hidden like [`bar`].
/// It appears only after a second, so the usual runs of a few milliseconds show nothing.
pub fn cycles(quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new_spinner();
    if let Ok(style) = ProgressStyle::with_template("rig: {spinner} {msg} [{elapsed}]") {
        bar.set_style(style);
    }
    bar
}

/// A bar counting `len` runs, hidden when `quiet` (e.g. `--json`) or when standard error is
/// not a terminal.
pub fn bar(len: usize, quiet: bool, what: &str) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(len as u64);
    if let Ok(style) = ProgressStyle::with_template("{msg} {bar:30} {pos}/{len} [{elapsed}]") {
        bar.set_style(style);
    }
    bar.set_message(what.to_string());
    bar
}

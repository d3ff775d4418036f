//! The progress bar of a long step of a command (fitting a collision model, testing many
//! configurations): drawn on a terminal with position, elapsed time and ETA; where stderr is
//! not a terminal (nohup, a pipe, a Slurm log), one plain line saying what started instead.

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressStyle};

/// A bar of `len` units (length may be reset later) labelled `message`.
pub fn task_bar(message: &str, len: u64) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        eprintln!("{message} …");
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(len).with_message(message.to_owned());
    bar.set_style(
        ProgressStyle::with_template("{msg} {bar:30} {pos}/{len}  elapsed {elapsed}  eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
}

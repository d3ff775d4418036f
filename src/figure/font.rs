//! The font every figure uses, embedded so that PNG text renders without system fonts.
//! DejaVu Sans; its licence is in `fonts/DejaVuSans-LICENSE.txt`.

use std::sync::Once;

static FONT: &[u8] = include_bytes!("fonts/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

/// Registers the embedded font as "sans-serif" with the plotting library (idempotent).
pub fn register() {
    REGISTER.call_once(|| {
        // The font is a valid TrueType file compiled into the binary; registration only fails
        // on invalid font data.
        if plotters::style::register_font("sans-serif", plotters::style::FontStyle::Normal, FONT).is_err() {
            eprintln!("warning: embedded font could not be registered; figures will have no text");
        }
    });
}

//! The colours every figure draws its series with, in order (matplotlib's "tab10" start).

use plotters::style::RGBColor;

/// Series colours; series i takes `PALETTE[i % PALETTE.len()]`.
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

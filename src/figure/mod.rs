//! What figures and tables for people are drawn with, below every module that draws one: the
//! embedded font, the palette, the curve plots, and digit grouping of large numbers.

pub mod curve;
pub mod font;
pub mod number;
pub mod palette;

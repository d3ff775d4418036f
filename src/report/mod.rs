//! Figures and tables for people: curves, fonts for the image backends, text tables.

pub mod curve;
pub mod eval_table;
pub mod font;
pub mod palette;
pub mod table;
pub mod thesis_tables;

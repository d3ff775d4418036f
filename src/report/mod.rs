//! Figures and tables for people: fonts for the image backends, text tables.

pub mod font;
pub mod table;

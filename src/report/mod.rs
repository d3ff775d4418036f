//! Tables for people: text tables, evaluation tables and the thesis's tables rebuilt from runs
//! (the figures' pieces are in [`crate::figure`]).

pub mod eval_table;
pub mod table;
pub mod thesis_tables;

//! Tables for people: text tables, evaluation tables, the thesis's tables rebuilt from runs and
//! their agreement with the thesis (the figures' pieces are in [`crate::figure`]).

pub mod agreement;
pub mod eval_table;
pub mod table;
pub mod thesis_tables;

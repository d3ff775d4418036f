//! Batched inverse kinematics: many targets at once, each solved by iterating the damped
//! least-squares step from a start configuration until within tolerance, on any
//! [`EnvBackend`](crate::backend::EnvBackend); the targets from a CSV file or drawn from a
//! workspace, several starts per target, the solutions as CSV.

pub mod csv;
pub mod problems;
pub mod solve;

pub use csv::{read_targets, solutions_csv};
pub use problems::{random_targets, with_restarts, IkProblems};
pub use solve::{best_of, errors, ik_params, solve, IkOptions, IkSolution, IkTarget};

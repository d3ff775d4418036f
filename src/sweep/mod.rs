//! Sweeps: a file that expands to many training runs ([`spec`]), a local worker pool that runs
//! them with skip-finished and resume ([`runner`]), and Slurm job-array scripts for running them
//! on a cluster, one array task per run ([`slurm`]), the finished runs as results a repository
//! holds ([`ship`]), and what their training cost ([`compute`]).

pub mod compute;
pub mod report;
pub mod runner;
pub mod ship;
pub mod slurm;
pub mod spec;

pub use spec::{Sweep, SweepRun};

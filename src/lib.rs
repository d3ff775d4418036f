//! reachrl: trains robot arms to reach positions and poses anywhere in a large workspace.
//!
//! Hybrid control: a damped-least-squares pseudo-inverse gives joint velocities and a PPO policy
//! adds corrective ones. The data flow follows the module tree:
//! config → [`robot`] → [`workspace`] → [`env`](mod@env) (per-environment math) → [`backend`] (batched
//! environments) → [`eval`] → [`report`].

// Index loops over joints and matrix entries mirror the WGSL kernels line by line.
#![allow(clippy::needless_range_loop)]
#![warn(missing_docs)]

pub mod backend;
pub mod bench;
pub mod cli;
pub mod collision;
pub mod config;
pub mod env;
pub mod error;
pub mod eval;
pub mod export;
pub mod host;
pub mod ik;
pub mod io;
pub mod kinematics;
pub mod math;
pub mod memory;
pub mod plan;
pub mod policy;
pub mod ppo;
pub mod report;
pub mod rng;
pub mod robot;
pub mod sweep;
pub mod thesis;
pub mod train;
pub mod workspace;

pub use error::{Error, Result};

//! reachrl: trains robot arms to reach positions and poses anywhere in a large workspace.
//!
//! Hybrid control: a damped-least-squares pseudo-inverse gives joint velocities and a PPO policy
//! adds corrective ones. The data flow follows the module tree, layer by layer:
//!
//! - **Description:** [`config`] (training and sweep files) → [`robot`] (URDF to a flat chain)
//!   → [`workspace`] (sampled reachable targets) and [`collision`] (the sphere model and the
//!   allowed pairs).
//! - **Environment:** [`kinematics`] and [`env`](mod@env) (per-environment math over
//!   [`math`]'s lanes) → [`backend`] (batches of environments on the CPU's vector units or a GPU).
//! - **Learning:** [`train`] runs the loop: rollouts of the [`policy`] networks on the backend
//!   (on a GPU backend the lockstep rollout, read back once), then [`ppo`]'s returns and update
//!   on the CPU; the curriculum and logs around them. It writes a run directory, which [`run`]
//!   reads and writes: its checkpoints and the trained policy they hold.
//! - **Measurement:** [`eval`] (fixed test episodes, Agents 5–8 and the trained policies of
//!   [`run`]) →
//!   [`report`] (tables, figures), [`export`] (ONNX), [`sweep`] (48 runs and the thesis's
//!   tables), [`thesis`] (the thesis's own figures, printed beside them), [`ik`] and [`plan`]
//!   (inverse kinematics and Agent 8's plans).
//! - **Across the layers:** [`agent`] (Agents 1–8: one number, name and description each).
//! - **Around them:** [`cli`], [`io`], [`host`], [`memory`], [`rng`], [`bench`](mod@bench), [`error`].

// Index loops over joints and matrix entries mirror the WGSL kernels line by line.
#![allow(clippy::needless_range_loop)]
#![warn(missing_docs)]

pub mod agent;
pub mod backend;
pub mod bench;
pub mod cli;
pub mod collision;
pub mod config;
pub mod env;
pub mod error;
pub mod eval;
pub mod export;
pub mod figure;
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
pub mod run;
pub mod sweep;
pub mod thesis;
pub mod train;
pub mod workspace;

pub use error::{Error, Result};

//! `reachrl._native`: the program's library as a Python extension module. Every function takes
//! and returns batches as numpy arrays (float32, one row per environment or configuration); the
//! Python package `reachrl` wraps these classes in Gymnasium's and Stable-Baselines3's
//! interfaces.

mod arrays;
mod config;
mod controller;
mod env;
mod planner;
mod policy;
mod robot;

use pyo3::prelude::*;

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<robot::Robot>()?;
    m.add_class::<env::Env>()?;
    m.add_class::<controller::BaseController>()?;
    m.add_class::<policy::Policy>()?;
    m.add_class::<planner::Planner>()?;
    Ok(())
}

//! `BaseController`: a task's base controller alone (Agent 5's DLS, Agent 6's joint-limit
//! handling, Agent 7's damper, as the config's `env.base` and `env.damper` say), for batches of
//! states; and the batched observation both it and `Policy` build.

use std::path::PathBuf;

use numpy::PyReadonlyArray2;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use reachrl::collision::CollisionModel;
use reachrl::eval::controller::{ControlState, Controller};
use reachrl::io::cache_dir::cache_dir;
use reachrl::robot::{load_robot, Robot};

use crate::arrays::{array, rows, same_rows, to_py};

/// The controller of `params` on `robot`, with its sphere model where the damper needs it.
pub fn controller_for(robot: &Robot, params: reachrl::env::EnvParams, cache: Option<&PathBuf>) -> PyResult<Controller> {
    let spheres = CollisionModel::spheres_if(params.damper.on(), robot, &cache_dir(cache)).map_err(to_py)?;
    Controller::new(robot.chain.clone(), params, spheres).map_err(to_py)
}

/// A batch of states from Python: `q`, `qd` `(n, dof)`, `target_pos` `(n, 3)`, `target_quat`
/// `(n, 4)` (x, y, z, w), as one tuple.
pub type States<'py> =
    (PyReadonlyArray2<'py, f32>, PyReadonlyArray2<'py, f32>, PyReadonlyArray2<'py, f32>, PyReadonlyArray2<'py, f32>);

/// The rows of a batch of states for `dof` joints as slices `(q, qd, target_pos, target_quat)`
/// and the row count, each array's width and the row counts checked.
#[allow(clippy::type_complexity)]
pub fn state_rows<'a>(
    (q, qd, target_pos, target_quat): &'a States<'_>,
    dof: usize,
) -> PyResult<((&'a [f32], &'a [f32], &'a [f32], &'a [f32]), usize)> {
    let (q, nq) = rows(q, "q", dof)?;
    let (qd, nqd) = rows(qd, "qd", dof)?;
    let (tp, ntp) = rows(target_pos, "target_pos", 3)?;
    let (tq, ntq) = rows(target_quat, "target_quat", 4)?;
    let n = same_rows(&[("q", nq), ("qd", nqd), ("target_pos", ntp), ("target_quat", ntq)])?;
    Ok(((q, qd, tp, tq), n))
}

/// Observations `(n, obs_dim)` and base velocities `(n, dof)` of a batch of states.
pub fn observe_batch(c: &Controller, states: &States<'_>) -> PyResult<(Vec<f32>, Vec<f32>, usize)> {
    let dof = c.chain.dof();
    let ((q, qd, tp, tq), n) = state_rows(states, dof)?;
    let dim = c.layout.dim();
    let (mut obs, mut base) = (vec![0.0; n * dim], Vec::with_capacity(n * dof));
    for e in 0..n {
        let s = ControlState {
            q: &q[e * dof..(e + 1) * dof],
            qd: &qd[e * dof..(e + 1) * dof],
            target_pos: [tp[3 * e], tp[3 * e + 1], tp[3 * e + 2]],
            target_quat: [tq[4 * e], tq[4 * e + 1], tq[4 * e + 2], tq[4 * e + 3]],
        };
        let v = c.observe(&s, &mut obs[e * dim..(e + 1) * dim]).map_err(to_py)?;
        base.extend_from_slice(&v[..dof]);
    }
    Ok((obs, base, n))
}

/// The base controller of a config's task (`config`, `keys` as for `Env`).
#[pyclass(module = "reachrl._native", frozen)]
pub struct BaseController {
    inner: Controller,
}

#[pymethods]
impl BaseController {
    #[new]
    #[pyo3(signature = (config=None, keys=None, cache_dir=None))]
    fn new(config: Option<PathBuf>, keys: Option<&Bound<'_, PyDict>>, cache_dir: Option<PathBuf>) -> PyResult<Self> {
        let cfg = crate::config::read(config, keys)?;
        let robot = load_robot(&cfg.robot).map_err(to_py)?;
        let mut params = cfg.env_params();
        params.control = reachrl::env::Control::Pinv;
        Ok(BaseController { inner: controller_for(&robot, params, cache_dir.as_ref())? })
    }

    /// Joints.
    #[getter]
    fn dof(&self) -> usize {
        self.inner.chain.dof()
    }

    /// Joint velocity commands `(n, dof)` (rad/s, before the velocity limits) for the states
    /// `(q, qd, target_pos, target_quat)` (`target_quat` ignored by the reach task).
    fn command<'py>(&self, py: Python<'py>, states: States<'py>) -> PyResult<Bound<'py, PyAny>> {
        let (_, base, n) = observe_batch(&self.inner, &states)?;
        let dof = self.inner.chain.dof();
        let cmd: Vec<f32> = base.chunks_exact(dof).flat_map(|b| self.inner.command(b, None)).collect();
        array(py, cmd, &[n, dof])
    }
}

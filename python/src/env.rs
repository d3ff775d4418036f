//! `Env`: a training config's environments, batched, stepped in lockstep by the program's CPU or
//! GPU backend; finished episodes restart at once (their final observation is returned beside).

use std::path::PathBuf;

use numpy::PyReadonlyArray2;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use reachrl::backend::EnvBackend;
use reachrl::config::TrainConfig;
use reachrl::env::ObsLayout;
use reachrl::robot::load_robot;
use reachrl::run::world::World;

use crate::arrays::{array, rows, to_py, transposed};

/// `num_envs` environments of a training config (`config`: a TOML file or a shipped config's
/// name; `keys`: dotted keys set on it, e.g. `{"robot": "panda", "task": "reach", "agent": 3}`).
#[pyclass(module = "reachrl._native", unsendable)]
pub struct Env {
    backend: Box<dyn EnvBackend>,
    cfg: TrainConfig,
    world: World,
    layout: ObsLayout,
    limits: Vec<f32>,
    dof: usize,
    device: String,
}

/// The observation layout as `(name, start, length, meaning)` rows.
pub fn layout_rows(layout: &ObsLayout) -> Vec<(String, usize, usize, String)> {
    layout.slices().iter().map(|s| (s.name.to_owned(), s.start, s.len, s.meaning.to_owned())).collect()
}

#[pymethods]
impl Env {
    #[new]
    #[pyo3(signature = (num_envs, config=None, keys=None, seed=None, cache_dir=None))]
    fn new(
        num_envs: usize,
        config: Option<PathBuf>,
        keys: Option<&Bound<'_, PyDict>>,
        seed: Option<u32>,
        cache_dir: Option<PathBuf>,
    ) -> PyResult<Self> {
        if num_envs == 0 {
            return Err(pyo3::exceptions::PyValueError::new_err("num_envs: 1 or more"));
        }
        let mut cfg = crate::config::read(config, keys)?;
        if let Some(s) = seed {
            cfg.seed = s;
        }
        let robot = load_robot(&cfg.robot).map_err(to_py)?;
        let world = World::load(&cfg, &robot, cache_dir.as_ref()).map_err(to_py)?;
        let params = cfg.env_params();
        let (backend, device) = world.environments(&cfg, &robot.chain, params, num_envs).map_err(to_py)?;
        Ok(Env {
            backend,
            layout: ObsLayout::new(robot.chain.dof(), &params),
            limits: reachrl::run::policy::action_limits(&robot.chain, &params),
            dof: robot.chain.dof(),
            cfg,
            world,
            device,
        })
    }

    /// Environments.
    #[getter]
    fn num_envs(&self) -> usize {
        self.backend.n_envs()
    }

    /// Joints (the action's length).
    #[getter]
    fn dof(&self) -> usize {
        self.dof
    }

    /// Observation length.
    #[getter]
    fn obs_dim(&self) -> usize {
        self.layout.dim()
    }

    /// The actions' bounds per joint (rad/s): a policy's output is clipped to ±these.
    #[getter]
    fn action_limits(&self) -> Vec<f32> {
        self.limits.clone()
    }

    /// The observation layout: `(name, start, length, meaning)` per part.
    #[getter]
    fn obs_layout(&self) -> Vec<(String, usize, usize, String)> {
        layout_rows(&self.layout)
    }

    /// The resolved config as TOML, every default written out.
    #[getter]
    fn config_toml(&self) -> String {
        self.cfg.to_toml()
    }

    /// Where the environments run.
    #[getter]
    fn device(&self) -> String {
        self.device.clone()
    }

    /// Episode length (steps).
    #[getter]
    fn episode_len(&self) -> u32 {
        self.cfg.env.episode_len
    }

    /// Control period (s).
    #[getter]
    fn dt(&self) -> f32 {
        self.cfg.env.dt
    }

    /// The config's training length (env steps; the agent's default where the config sets none).
    #[getter]
    fn total_steps(&self) -> u64 {
        self.cfg.total_steps()
    }

    /// Starts a fresh episode in every environment; returns the observations `(n, obs_dim)`.
    fn reset<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.backend.reset();
        self.obs(py)
    }

    /// Starts environment i at workspace point `starts[i]` with the target of point
    /// `targets[i]`; returns the observations.
    fn reset_to<'py>(&mut self, py: Python<'py>, starts: Vec<u32>, targets: Vec<u32>) -> PyResult<Bound<'py, PyAny>> {
        let (n, points) = (self.backend.n_envs(), self.world.workspace.len() as u32);
        if starts.len() != n || targets.len() != n {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "reset_to: {} starts and {} targets for {n} environments",
                starts.len(),
                targets.len()
            )));
        }
        if let Some(bad) = starts.iter().chain(&targets).find(|&&i| i >= points) {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "reset_to: point {bad} is not in the workspace (0..{points})"
            )));
        }
        self.backend.reset_to(&starts, &targets);
        self.obs(py)
    }

    /// The first `count` fixed test episodes as (start points, target points), the ones
    /// `reachrl eval` runs.
    fn test_episodes(&self, count: usize) -> (Vec<u32>, Vec<u32>) {
        self.world.test_episodes(count)
    }

    /// One control step with `actions` `(n, dof)` (rad/s; hybrid agents: the residual added to
    /// the base velocity). Returns observations, rewards, terminated and truncated flags, and
    /// where an episode ended, every environment's final observation and final distance (m),
    /// valid where it ended (`None` for both where none did).
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray2<'py, f32>,
    ) -> PyResult<(
        Bound<'py, PyAny>,
        Bound<'py, PyAny>,
        Bound<'py, PyAny>,
        Bound<'py, PyAny>,
        Option<Bound<'py, PyAny>>,
        Option<Bound<'py, PyAny>>,
    )> {
        let n = self.backend.n_envs();
        let (a, rows_given) = rows(&actions, "actions", self.dof)?;
        if rows_given != n {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "actions: {rows_given} rows for {n} environments"
            )));
        }
        self.backend.step(a);
        let out = self.backend.outputs();
        let dim = self.layout.dim();
        let flags = |v: &[u8]| v.iter().map(|&x| x != 0).collect::<Vec<bool>>();
        let ended = out.terminated.iter().chain(&out.truncated).any(|&x| x != 0);
        Ok((
            array(py, out.obs.clone(), &[n, dim])?,
            array(py, out.reward.clone(), &[n])?,
            array(py, flags(&out.terminated), &[n])?,
            array(py, flags(&out.truncated), &[n])?,
            if ended { Some(array(py, out.ends.obs.clone(), &[n, dim])?) } else { None },
            if ended { Some(array(py, out.ends.distance.clone(), &[n])?) } else { None },
        ))
    }

    /// The current observations `(n, obs_dim)`.
    fn obs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        array(py, self.backend.outputs().obs.clone(), &[self.backend.n_envs(), self.layout.dim()])
    }

    /// The environments' state: `q`, `qd` `(n, dof)`, `target_pos` `(n, 3)`, `target_quat`
    /// `(n, 4)` as (x, y, z, w), `t` `(n,)` (steps into the episode).
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (s, _) = self.backend.snapshot();
        let n = self.backend.n_envs();
        let d = PyDict::new(py);
        d.set_item("q", transposed(py, &s.q, self.dof, n)?)?;
        d.set_item("qd", transposed(py, &s.qd, self.dof, n)?)?;
        d.set_item("target_pos", transposed(py, &s.target_pos, 3, n)?)?;
        d.set_item("target_quat", transposed(py, &s.target_quat, 4, n)?)?;
        d.set_item("t", array(py, s.t, &[n])?)?;
        Ok(d)
    }
}

//! `Planner`: Agent 8's plans for batches of states — a collision-free joint goal from batched
//! IK with restarts (the solution nearest the start), then a joint path to it checked on the
//! sphere model (straight where free, else RRT-Connect), as the program's evaluation plans them.

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::PyDict;
use reachrl::ik::solve::IkTarget;
use reachrl::plan::agent8::{plan_from, PlanFailure, PlannerParams, Requests};
use reachrl::robot::{load_robot, Robot};
use reachrl::run::World;

use crate::arrays::{array, to_py};
use crate::controller::{state_rows, States};

/// Agent 8's planner on a config's robot, task and workspace; paths are checked on the sphere
/// model where the config has collisions on.
#[pyclass(module = "reachrl._native", frozen)]
pub struct Planner {
    robot: Robot,
    world: World,
    pose: bool,
    collisions: bool,
    threads: usize,
}

#[pymethods]
impl Planner {
    #[new]
    #[pyo3(signature = (config=None, keys=None, cache_dir=None))]
    fn new(config: Option<PathBuf>, keys: Option<&Bound<'_, PyDict>>, cache_dir: Option<PathBuf>) -> PyResult<Self> {
        let cfg = crate::config::read(config, keys)?;
        let robot = load_robot(&cfg.robot).map_err(to_py)?;
        let world = World::load(&cfg, &robot, cache_dir.as_ref()).map_err(to_py)?;
        let pose = cfg.task == reachrl::env::Task::Pose;
        Ok(Planner { robot, world, pose, collisions: cfg.collisions, threads: cfg.threads })
    }

    /// Joints.
    #[getter]
    fn dof(&self) -> usize {
        self.robot.chain.dof()
    }

    /// One plan per state `(q, qd, target_pos, target_quat)` (`qd` unused; `target_quat`
    /// (x, y, z, w) ignored by the reach task): the waypoints `(k, dof)` from `q` to the goal,
    /// or why there is none (`"no goal"`: no IK start reached the target, `"no free goal"`:
    /// every solution collides, `"no path"`: RRT-Connect gave up).
    fn plan<'py>(&self, py: Python<'py>, states: States<'py>) -> PyResult<Vec<Bound<'py, PyAny>>> {
        let dof = self.robot.chain.dof();
        let ((q, _, tp, tq), n) = state_rows(&states, dof)?;
        let targets: Vec<IkTarget> = (0..n)
            .map(|e| IkTarget {
                pos: [tp[3 * e], tp[3 * e + 1], tp[3 * e + 2]],
                quat: self.pose.then(|| [tq[4 * e], tq[4 * e + 1], tq[4 * e + 2], tq[4 * e + 3]]),
            })
            .collect();
        let model = self.world.collision.as_deref().filter(|_| self.collisions);
        // Each state keyed by its row, as the program keys its evaluation episodes.
        let keys: Vec<u32> = (0..n as u32).collect();
        let plans = py
            .allow_threads(|| {
                plan_from(
                    &self.robot.chain,
                    &self.world.workspace,
                    model,
                    Requests { starts: q, targets: &targets, keys: &keys },
                    &PlannerParams::default(),
                    self.threads,
                )
            })
            .map_err(to_py)?;
        plans
            .plans
            .into_iter()
            .map(|p| match p {
                Ok(waypoints) => {
                    let k = waypoints.len();
                    array(py, waypoints.iter().flat_map(|w| w[..dof].iter().copied()).collect::<Vec<f32>>(), &[k, dof])
                }
                Err(f) => Ok(pyo3::types::PyString::new(
                    py,
                    match f {
                        PlanFailure::NoGoal => "no goal",
                        PlanFailure::NoFreeGoal => "no free goal",
                        PlanFailure::NoPath => "no path",
                    },
                )
                .into_any()),
            })
            .collect()
    }
}

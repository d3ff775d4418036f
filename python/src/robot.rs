//! `Robot`: a shipped arm or any URDF / robot.toml, with batched forward kinematics and
//! Jacobians.

use numpy::PyReadonlyArray2;
use pyo3::prelude::*;
use reachrl::kinematics::{forward, jacobian, JointFrames};
use reachrl::math::{Quat, Quaternion, Transform};

use crate::arrays::{array, rows, to_py};

/// A robot arm: `Robot("panda")`, `Robot("path/to/robot.toml")` or a URDF path.
#[pyclass(module = "reachrl._native", frozen)]
pub struct Robot {
    pub inner: reachrl::robot::Robot,
}

#[pymethods]
impl Robot {
    #[new]
    fn new(spec: &str) -> PyResult<Self> {
        Ok(Robot { inner: reachrl::robot::load_robot(spec).map_err(to_py)? })
    }

    /// Short name.
    #[getter]
    fn name(&self) -> String {
        self.inner.chain.name.clone()
    }

    /// Joints of the chain.
    #[getter]
    fn dof(&self) -> usize {
        self.inner.chain.dof()
    }

    /// Joint names, base to end effector.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.inner.chain.joints.iter().map(|j| j.name.clone()).collect()
    }

    /// Lower position limits (rad; −inf for continuous joints).
    #[getter]
    fn lower(&self) -> Vec<f32> {
        self.inner.chain.joints.iter().map(|j| if j.is_limited() { j.lower } else { f32::NEG_INFINITY }).collect()
    }

    /// Upper position limits (rad; +inf for continuous joints).
    #[getter]
    fn upper(&self) -> Vec<f32> {
        self.inner.chain.joints.iter().map(|j| if j.is_limited() { j.upper } else { f32::INFINITY }).collect()
    }

    /// Velocity limits (rad/s).
    #[getter]
    fn velocity_limits(&self) -> Vec<f32> {
        self.inner.chain.joints.iter().map(|j| j.velocity).collect()
    }

    /// The link poses are expressed in.
    #[getter]
    fn base_link(&self) -> String {
        self.inner.chain.base_link.clone()
    }

    /// The end-effector link.
    #[getter]
    fn ee_link(&self) -> String {
        self.inner.chain.ee_link.clone()
    }

    /// End-effector poses of configurations `q` `(n, dof)`: positions `(n, 3)` (m, base frame)
    /// and orientations `(n, 4)` as (x, y, z, w).
    fn fk<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray2<'py, f32>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let chain = &self.inner.chain;
        let (q, n) = rows(&q, "q", chain.dof())?;
        let (mut pos, mut quat) = (Vec::with_capacity(3 * n), Vec::with_capacity(4 * n));
        for row in q.chunks_exact(chain.dof()) {
            let ee = forward(chain, row, &mut JointFrames::default());
            let [x, y, z] = ee.axes();
            pos.extend_from_slice(&ee.translation().to_array());
            quat.extend_from_slice(&<Quat as Quaternion>::from_rotation_axes(x, y, z).normalize().to_array());
        }
        Ok((array(py, pos, &[n, 3])?, array(py, quat, &[n, 4])?))
    }

    /// End-effector Jacobians of configurations `q` `(n, dof)`: `(n, 6, dof)`, rows 0–2 the
    /// linear velocity (m/s per rad/s), rows 3–5 the angular velocity, in the base frame.
    fn jacobian<'py>(&self, py: Python<'py>, q: PyReadonlyArray2<'py, f32>) -> PyResult<Bound<'py, PyAny>> {
        let chain = &self.inner.chain;
        let dof = chain.dof();
        let (q, n) = rows(&q, "q", dof)?;
        let mut out = Vec::with_capacity(6 * dof * n);
        for row in q.chunks_exact(dof) {
            let mut frames = JointFrames::default();
            let ee = forward(chain, row, &mut frames);
            let j = jacobian(chain, &frames, ee.translation());
            for r in 0..6 {
                out.extend((0..dof).map(|c| j.get(r, c)));
            }
        }
        array(py, out, &[n, 6, dof])
    }

    fn __repr__(&self) -> String {
        format!("Robot('{}', dof={}, joints={:?})", self.name(), self.dof(), self.joint_names())
    }
}

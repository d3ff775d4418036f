//! The controller as a deployment runs it, one state at a time: from a joint configuration, the
//! velocity read back last step and a target, the observation the policy reads and the joint
//! velocity command the environment step would apply (base velocity, damper, residual,
//! switching, action bound). It is the environment step without the integration, so a robot
//! outside the program (a simulator, hardware) runs a shipped agent exactly as evaluation does.

use std::sync::Arc;

use crate::collision::SphereModel;
use crate::env::damper::damp;
use crate::env::integrate::command;
use crate::env::{measure, Control, EnvParams, ObsLayout, Proximity};
use crate::error::{Error, Result};
use crate::math::{Quat, Real, Vec3, MAX_DOF};
use crate::robot::Chain;

/// One state of the robot and its target.
#[derive(Clone, Copy, Debug)]
pub struct ControlState<'a> {
    /// Joint positions (rad, `dof`).
    pub q: &'a [Real],
    /// Joint velocities read back after the last step (rad/s, `dof`; zero at an episode start).
    pub qd: &'a [Real],
    /// Target position (m, base frame).
    pub target_pos: [Real; 3],
    /// Target orientation as (x, y, z, w).
    pub target_quat: [Real; 4],
}

/// The base controller of a task (Agent 5's DLS, Agent 6's joint-limit handling, Agent 7's
/// damper, as the task's parameters say), with the observation it gives a policy.
#[derive(Clone)]
pub struct Controller {
    /// The robot.
    pub chain: Chain,
    /// The task's parameters.
    pub params: EnvParams,
    /// The observation layout.
    pub layout: ObsLayout,
    spheres: Option<Arc<SphereModel>>,
}

impl Controller {
    /// The controller of `params` on `chain`; the damper and self-collision distances need the
    /// robot's sphere model.
    pub fn new(chain: Chain, params: EnvParams, spheres: Option<Arc<SphereModel>>) -> Result<Self> {
        let needs = [("the damper", params.damper.on()), ("env.proximity", params.proximity.on())];
        if let Some((what, _)) = needs.iter().find(|(_, on)| *on).filter(|_| spheres.is_none()) {
            return Err(Error::InvalidValue {
                what: (*what).into(),
                value: "on".into(),
                valid: "a robot with a collision model".into(),
            });
        }
        let layout = ObsLayout::new(chain.dof(), &params);
        Ok(Controller { chain, params, layout, spheres })
    }

    /// Checks a state's lengths against the robot.
    fn check(&self, s: &ControlState<'_>) -> Result<()> {
        let dof = self.chain.dof();
        for (what, len) in [("q", s.q.len()), ("qd", s.qd.len())] {
            if len != dof {
                return Err(Error::InvalidValue {
                    what: what.into(),
                    value: format!("{len} entries"),
                    valid: format!(
                        "{dof} entries, one per joint of {} ({})",
                        self.chain.name,
                        self.chain.joint_names()
                    ),
                });
            }
        }
        Ok(())
    }

    /// The base controller's joint velocity at `s` (after the damper, where on): what the
    /// observation's `qd_pinv` holds and what a hybrid agent's residual is added to.
    /// Writes the observation to `obs` (`layout.dim()` entries).
    pub fn observe(&self, s: &ControlState<'_>, obs: &mut [Real]) -> Result<[Real; MAX_DOF]> {
        self.check(s)?;
        let dof = self.chain.dof();
        let mut m = measure(
            &self.chain,
            &self.params,
            s.q,
            Vec3::from_array(s.target_pos),
            Quat::from_array(s.target_quat).normalize(),
        );
        let mut near = Proximity::far();
        if let Some(model) = &self.spheres {
            damp(&self.chain, model, &self.params.damper, s.q, &mut m.qd_pinv[..dof]);
            if self.params.proximity.on() {
                near = Proximity::at(&self.chain, model, &self.params.proximity, s.q);
            }
        }
        self.layout.write(s.q, s.qd, &m, &near, self.params.success_radius, &mut obs[..self.layout.dim()]);
        Ok(m.qd_pinv)
    }

    /// The joint velocity command (rad/s, `dof`) for the base velocity `qd_pinv` and a policy's
    /// `action`, before the joints' velocity limits, which the actuator applies; without an
    /// action, the base controller's command alone (Agents 5, 6, 7).
    pub fn command(&self, qd_pinv: &[Real], action: Option<&[Real]>) -> Vec<Real> {
        let dof = self.chain.dof();
        let mut p = self.params;
        let mut a = [0.0; MAX_DOF];
        match action {
            Some(action) => a[..dof].copy_from_slice(&action[..dof]),
            None => p.control = Control::Pinv,
        }
        command(&p, qd_pinv, &a, dof)[..dof].to_vec()
    }
}

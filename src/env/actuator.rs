//! How a commanded joint velocity becomes motion and a velocity reading: `kinematic` (the joint
//! moves at the command; the thesis's text) or `servo`, a first-order model of a position servo
//! that is sent `q + dt·v` each step, as the thesis author's PyBullet arm was
//! (`tools/fit_servo.py` measures PyBullet's response and fits the model per arm).
//!
//! The servo model, per joint, with `v` the bounded command and `r` the velocity read back
//! after the previous step (0 at a reset):
//!
//! | quantity | model |
//! |---|---|
//! | achieved rate `(q' − q)/dt` | `displacement·v + displacement_carry·r` |
//! | velocity read back `r'` | `readback·v + readback_carry·r` |
//!
//! The reading is what the observation, the reward's velocity term and the MJV see. At a
//! position limit the joint stops there and reads back the rate it achieved.

use serde::{Deserialize, Serialize};

use crate::math::Real;

/// The four coefficients of the servo model (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ServoModel {
    /// Achieved rate per unit of command.
    pub displacement: Real,
    /// Achieved rate per unit of the previous reading (the arm's momentum).
    pub displacement_carry: Real,
    /// Reading per unit of command.
    pub readback: Real,
    /// Reading per unit of the previous reading.
    pub readback_carry: Real,
}

impl ServoModel {
    /// Whether every coefficient is finite and the model is stable (each carry within ±1).
    pub fn is_sane(&self) -> bool {
        let finite = [self.displacement, self.displacement_carry, self.readback, self.readback_carry]
            .iter()
            .all(|c| c.is_finite());
        finite && self.displacement_carry.abs() < 1.0 && self.readback_carry.abs() < 1.0
    }
}

/// `[env] actuator`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum Actuator {
    /// The joint moves at the commanded velocity and reads it back.
    #[default]
    Kinematic,
    /// A fitted position servo.
    Servo(ServoModel),
}

impl Actuator {
    /// The servo's model, if this is one.
    pub fn servo(&self) -> Option<&ServoModel> {
        match self {
            Actuator::Kinematic => None,
            Actuator::Servo(s) => Some(s),
        }
    }
}

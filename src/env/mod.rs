//! The reaching and pose tasks as per-environment functions (observation, reward, command,
//! integration, reset), shared by every backend. Batching lives in [`crate::backend`].

pub mod actuator;
pub mod damper;
pub mod integrate;
pub mod measure;
pub mod observation;
pub mod params;
pub mod proximity;
pub mod reward;

pub use actuator::{Actuator, ServoModel};
pub use damper::DamperParams;
pub use measure::{measure, Measure};
pub use observation::ObsLayout;
pub use params::{Control, EnvParams, RewardWeights, Task};
pub use proximity::{Proximity, ProximityParams};
pub use reward::RewardTerms;

//! What a policy was trained on, recorded in each checkpoint's `trainer.json`: the robot's
//! chain (joints, limits, origins, end effector), the task, the agent and the environment
//! settings that shape observations, actions, rewards and episodes. A policy opened under a
//! `config.toml` (or robot) that no longer matches the record is refused, naming what changed;
//! checkpoints written before the record existed carry none and are read as they are.

use serde::{Deserialize, Serialize};

use super::policy::TrainedPolicy;
use crate::agent::Agent;
use crate::env::{Control, EnvParams, Task};
use crate::robot::Chain;

/// The training-relevant settings of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainedWith {
    /// The robot's name.
    pub robot: String,
    /// FNV-1a hash (hex) of the chain: joints with kinds and limits, origins, end effector.
    pub chain: String,
    /// The agent (1–4).
    pub agent: Agent,
    /// The environment settings (task, control, period, damping, gain, episode length,
    /// reward weights, collisions, base controller …) as the run resolved them.
    pub env: serde_json::Value,
}

impl TrainedWith {
    /// The record of `p`'s config and robot.
    pub fn of(p: &TrainedPolicy) -> Self {
        TrainedWith {
            robot: p.robot.chain.name.clone(),
            chain: chain_hash(&p.robot.chain),
            agent: p.cfg.agent,
            env: serde_json::to_value(p.params).unwrap_or_default(),
        }
    }

    /// What differs in `now`, one "what: then → now" each.
    pub fn differences(&self, now: &TrainedWith) -> Vec<String> {
        let mut d = Vec::new();
        if self.robot != now.robot {
            d.push(format!("robot: {} → {}", self.robot, now.robot));
        } else if self.chain != now.chain {
            d.push(format!("robot {}'s chain (joints, limits or origins) changed", self.robot));
        }
        if self.agent != now.agent {
            d.push(format!("agent: {} → {}", self.agent, now.agent));
        }
        if let (Some(a), Some(b)) = (self.env.as_object(), now.env.as_object()) {
            let keys: std::collections::BTreeSet<&String> = a.keys().chain(b.keys()).collect();
            // A setting newer than one side's record reads there as its default.
            let defaults = serde_json::to_value(EnvParams::new(Task::Reach, Control::Pure)).unwrap_or_default();
            for k in keys {
                let (x, y) = (a.get(k).or(defaults.get(k)), b.get(k).or(defaults.get(k)));
                if x != y {
                    let show = |v: Option<&serde_json::Value>| v.map_or("none".to_owned(), |v| v.to_string());
                    d.push(format!("env.{k}: {} → {}", show(x), show(y)));
                }
            }
        } else if self.env != now.env {
            d.push("the environment settings".into());
        }
        d
    }
}

/// FNV-1a over the chain's joints and the bits of its transforms.
fn chain_hash(c: &Chain) -> String {
    let mut bytes = serde_json::to_vec(&c.joints).unwrap_or_default();
    for iso in c.origins.iter().chain([&c.ee_offset]) {
        bytes.extend(iso.to_cols_array().iter().flat_map(|v| v.to_bits().to_le_bytes()));
    }
    let h = bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| (h ^ b as u64).wrapping_mul(0x100_0000_01b3));
    format!("{h:016x}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::{Actuator, ServoModel};

    fn record(env: &EnvParams, drop: &[&str]) -> TrainedWith {
        let mut env = serde_json::to_value(env).unwrap();
        for k in drop {
            env.as_object_mut().unwrap().remove(*k);
        }
        TrainedWith { robot: "arm".into(), chain: "0".into(), agent: Agent::Hybrid, env }
    }

    /// A record written before a setting existed matches a run that leaves it at its default,
    /// and differs from one that sets it.
    #[test]
    fn a_setting_missing_from_an_older_record_reads_as_its_default() {
        let plain = EnvParams::new(Task::Reach, Control::Hybrid);
        let old = record(&plain, &["actuator", "observe_positions", "orientation_error"]);
        assert_eq!(old.differences(&record(&plain, &[])), Vec::<String>::new());
        let servo = Actuator::Servo(ServoModel {
            displacement: 0.7,
            displacement_carry: 0.3,
            readback: 0.4,
            readback_carry: 0.1,
        });
        let d = old.differences(&record(&EnvParams { actuator: servo, ..plain }, &[]));
        assert_eq!(d.len(), 1, "{d:?}");
        assert!(d[0].starts_with("env.actuator: {\"kind\":\"kinematic\"} → "), "{d:?}");
    }
}

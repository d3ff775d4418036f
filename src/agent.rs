//! Every controller the program runs, numbered as the thesis numbers its agents: the four it
//! trains (1–4), its pseudo-inverse baseline (5, the thesis's "Pseudo"), and the controllers
//! beyond it (6–8). Each has one number, one name and one description here, and the training
//! config, `eval --agent`, the report's rows and legends, the exported metadata and the thesis's
//! reference rows all read them from this type.

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::env::params::{Base, JointLimitParams};
use crate::env::{Control, DamperParams, EnvParams};

/// A controller, by its agent number.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(try_from = "u8", into = "u8")]
pub enum Agent {
    /// 1: pure RL.
    PureRl = 1,
    /// 2: pure RL with curriculum.
    PureRlCurriculum = 2,
    /// 3: hybrid (DLS + RL).
    Hybrid = 3,
    /// 4: hybrid with curriculum.
    HybridCurriculum = 4,
    /// 5: the damped-least-squares pseudo-inverse alone (the thesis's "Pseudo").
    Pinv = 5,
    /// 6: DLS with joint-limit handling (`docs/agent6.md`).
    Nullspace = 6,
    /// 7: Agent 6 with the self-collision velocity damper (`docs/agent7.md`).
    Damper = 7,
    /// 8: a planned joint path to a collision-free IK goal, then DLS (`docs/agent8.md`).
    Planner = 8,
}

/// What the valid agent numbers are, for error messages.
const VALID: &str = "1 (pure RL), 2 (pure RL + curriculum), 3 (hybrid), 4 (hybrid + curriculum), 5 (pinv), 6 (nullspace), 7 (damper), 8 (planner)";

impl Agent {
    /// Every agent, by number.
    pub const ALL: [Agent; 8] = [
        Agent::PureRl,
        Agent::PureRlCurriculum,
        Agent::Hybrid,
        Agent::HybridCurriculum,
        Agent::Pinv,
        Agent::Nullspace,
        Agent::Damper,
        Agent::Planner,
    ];

    /// The trained agents (1–4).
    pub const TRAINED: [Agent; 4] = [Agent::PureRl, Agent::PureRlCurriculum, Agent::Hybrid, Agent::HybridCurriculum];

    /// The controllers that run without learning (5–8), which `eval --agent` names.
    pub const UNTRAINED: [Agent; 4] = [Agent::Pinv, Agent::Nullspace, Agent::Damper, Agent::Planner];

    /// The agent number (1–8).
    pub fn number(self) -> u8 {
        self as u8
    }

    /// The agent of a number, if it is one.
    pub fn from_number(n: u8) -> Option<Agent> {
        Agent::ALL.into_iter().find(|a| a.number() == n)
    }

    /// The name on the command line and in `eval`'s JSON: `pure-rl`, `pure-rl-curriculum`,
    /// `hybrid`, `hybrid-curriculum`, `pinv`, `nullspace`, `damper`, `planner`.
    pub fn name(self) -> &'static str {
        match self {
            Agent::PureRl => "pure-rl",
            Agent::PureRlCurriculum => "pure-rl-curriculum",
            Agent::Hybrid => "hybrid",
            Agent::HybridCurriculum => "hybrid-curriculum",
            Agent::Pinv => "pinv",
            Agent::Nullspace => "nullspace",
            Agent::Damper => "damper",
            Agent::Planner => "planner",
        }
    }

    /// The label of the agent's rows in the thesis's tables: its number, and "Pseudo" for
    /// Agent 5 as the thesis writes it.
    pub fn label(self) -> String {
        match self {
            Agent::Pinv => "Pseudo".to_owned(),
            a => a.number().to_string(),
        }
    }

    /// The label of the agent's row with or without switching: `3`, `3/Sw`.
    pub fn row_label(self, switching: bool) -> String {
        format!("{}{}", self.label(), if switching { "/Sw" } else { "" })
    }

    /// What the agent does, in a phrase (`eval --help`, the tables' legends).
    pub fn description(self) -> &'static str {
        match self {
            Agent::PureRl => "pure RL: the policy's action is the joint velocity",
            Agent::PureRlCurriculum => "pure RL with the curriculum",
            Agent::Hybrid => "hybrid: DLS plus the policy's correction",
            Agent::HybridCurriculum => "hybrid with the curriculum",
            Agent::Pinv => "the raw damped-least-squares pseudo-inverse",
            Agent::Nullspace => "DLS with joint-limit handling (docs/agent6.md)",
            Agent::Damper => "Agent 6 with a self-collision velocity damper on the sphere distances (docs/agent7.md)",
            Agent::Planner => "a planned joint path to a collision-free IK goal, then DLS (docs/agent8.md)",
        }
    }

    /// The controller's title in recordings (MCAP `controller`), for the agents without learning.
    pub fn title(self) -> String {
        let what = match self {
            Agent::Pinv => "DLS",
            Agent::Nullspace => "DLS with joint-limit handling",
            Agent::Damper => "DLS, joint limits, self-collision damper",
            Agent::Planner => "planned path, then the base controller",
            a => a.description(),
        };
        format!("Agent {} ({what})", self.number())
    }

    /// Whether the agent is a trained policy (1–4).
    pub fn trained(self) -> bool {
        self.number() <= 4
    }

    /// Whether the DLS velocity is part of a trained agent's command.
    pub fn hybrid(self) -> bool {
        matches!(self, Agent::Hybrid | Agent::HybridCurriculum)
    }

    /// Whether a trained agent follows the curriculum.
    pub fn curriculum(self) -> bool {
        matches!(self, Agent::PureRlCurriculum | Agent::HybridCurriculum)
    }

    /// The thesis's training length: hybrid 18 M steps, pure RL 33 M.
    pub fn default_steps(self) -> u64 {
        if self.hybrid() {
            18_000_000
        } else {
            33_000_000
        }
    }

    /// How the commanded velocity is formed: the action (1–2), DLS plus the action (3–4), or the
    /// base controller's velocity alone (5–8).
    pub fn control(self) -> Control {
        match self {
            Agent::PureRl | Agent::PureRlCurriculum => Control::Pure,
            Agent::Hybrid | Agent::HybridCurriculum => Control::Hybrid,
            _ => Control::Pinv,
        }
    }

    /// `env` as this agent runs it. The agents without learning set their base controller:
    /// Agent 5 plain DLS; 6 DLS with joint-limit handling (`limits`); 7 that with the
    /// self-collision `damper`; 8 Agent 6's base, falling back on Agent 7's damper where
    /// `env.collisions` count. The trained agents keep the base their config names
    /// (`[env] base`) and set only how their action enters the command.
    pub fn env(self, env: EnvParams, limits: JointLimitParams, damper: DamperParams) -> EnvParams {
        let (base, damper) = match self {
            Agent::Pinv => (Base::Dls, DamperParams::OFF),
            Agent::Nullspace => (Base::Nullspace(limits), DamperParams::OFF),
            Agent::Damper => (Base::Nullspace(limits), damper),
            Agent::Planner if env.collisions => (Base::Nullspace(limits), damper),
            Agent::Planner => (Base::Nullspace(limits), DamperParams::OFF),
            _ => (env.base, env.damper),
        };
        EnvParams { control: self.control(), base, damper, ..env }
    }

    /// The agent a base controller is: 5 for `Base::Dls`, 6 for `Base::Nullspace`.
    pub fn of_base(base: &Base) -> Agent {
        match base {
            Base::Dls => Agent::Pinv,
            Base::Nullspace(_) => Agent::Nullspace,
        }
    }
}

impl TryFrom<u8> for Agent {
    type Error = String;
    fn try_from(n: u8) -> Result<Self, String> {
        Agent::from_number(n).ok_or_else(|| format!("agent {n}: valid agents are {VALID}"))
    }
}

impl From<Agent> for u8 {
    fn from(a: Agent) -> u8 {
        a.number()
    }
}

impl std::fmt::Display for Agent {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.number())
    }
}

/// `eval --agent`: the agents without learning, by name, each with its description.
impl clap::ValueEnum for Agent {
    fn value_variants<'a>() -> &'a [Self] {
        &Agent::UNTRAINED
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        (!self.trained()).then(|| clap::builder::PossibleValue::new(self.name()).help(self.description()))
    }
}

/// A training config's `agent = n`: the number of a trained agent (1–4).
pub mod trained_number {
    use super::*;

    /// Writes the number.
    pub fn serialize<S: Serializer>(a: &Agent, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_u8(a.number())
    }

    /// Reads a number and refuses one that is not a trained agent's.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Agent, D::Error> {
        let n = u8::deserialize(d)?;
        match Agent::from_number(n) {
            Some(a) if a.trained() => Ok(a),
            _ => Err(serde::de::Error::custom(format!(
                "agent = {n}: valid agents are 1 (pure RL), 2 (pure RL + curriculum), 3 (hybrid), 4 (hybrid + curriculum); agents 5–8 (pinv, nullspace, damper, planner) are evaluated, not trained"
            ))),
        }
    }
}

/// A training config's `[env] base`: the base controller a hybrid corrects, `"dls"` (Agent 5)
/// or `"nullspace"` (Agent 6).
pub mod base_name {
    use super::*;

    /// Writes `"dls"`, `"nullspace"` or `"planner"`.
    pub fn serialize<S: Serializer>(a: &Agent, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(if *a == Agent::Pinv { "dls" } else { a.name() })
    }

    /// Reads `"dls"`, `"nullspace"` or `"planner"`.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Agent, D::Error> {
        match String::deserialize(d)?.as_str() {
            "dls" => Ok(Agent::Pinv),
            "nullspace" => Ok(Agent::Nullspace),
            "planner" => Ok(Agent::Planner),
            other => Err(serde::de::Error::custom(format!(
                "base = \"{other}\": valid bases are \"dls\" (Agent 5), \"nullspace\" (Agent 6) and \"planner\" (Agent 8's planned path, then Agent 6)"
            ))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_names_and_labels_are_each_agents_own() {
        for (i, a) in Agent::ALL.into_iter().enumerate() {
            assert_eq!(a.number() as usize, i + 1);
            assert_eq!(Agent::try_from(a.number()), Ok(a));
            assert_eq!(Agent::ALL.iter().filter(|b| b.name() == a.name()).count(), 1);
            assert_eq!(Agent::ALL.iter().filter(|b| b.label() == a.label()).count(), 1);
        }
        assert_eq!(Agent::Pinv.label(), "Pseudo");
        assert_eq!(Agent::Damper.label(), "7");
        assert_eq!(Agent::Hybrid.row_label(true), "3/Sw");
        assert!(Agent::try_from(9).unwrap_err().contains("valid agents are 1"));
        assert_eq!(Agent::UNTRAINED.iter().filter(|a| a.trained()).count(), 0);
        assert!(Agent::TRAINED.iter().all(|a| a.trained()));
        assert_eq!(Agent::ALL.iter().filter(|a| a.trained()).count(), Agent::TRAINED.len());
    }

    #[test]
    fn each_agent_without_learning_sets_its_own_base_and_damper() {
        let limits = JointLimitParams::default();
        let env = EnvParams::new(crate::env::Task::Reach, Control::Hybrid);
        let set = |a: Agent, collisions: bool| a.env(EnvParams { collisions, ..env }, limits, DamperParams::AGENT7);
        assert_eq!(set(Agent::Pinv, true).base, Base::Dls);
        assert!(!set(Agent::Pinv, true).damper.on());
        assert_eq!(set(Agent::Nullspace, true).base, Base::Nullspace(limits));
        assert!(!set(Agent::Nullspace, true).damper.on());
        assert!(set(Agent::Damper, false).damper.on());
        assert!(set(Agent::Planner, true).damper.on());
        assert!(!set(Agent::Planner, false).damper.on());
        assert!(Agent::UNTRAINED.iter().all(|a| set(*a, false).control == Control::Pinv));
        // A trained agent keeps its config's base and sets its control.
        let hybrid_on_a6 = EnvParams { base: Base::Nullspace(limits), control: Control::Pure, ..env };
        let e = Agent::Hybrid.env(hybrid_on_a6, JointLimitParams { gain: 9.0, ..limits }, DamperParams::AGENT7);
        assert_eq!((e.base, e.control, e.damper.on()), (Base::Nullspace(limits), Control::Hybrid, false));
        assert_eq!(Agent::PureRl.env(env, limits, DamperParams::AGENT7).control, Control::Pure);
        assert_eq!(Agent::of_base(&Base::Nullspace(limits)), Agent::Nullspace);
    }

    #[test]
    fn the_config_reads_trained_agents_and_bases_by_their_names() {
        #[derive(Deserialize, Serialize)]
        struct T {
            #[serde(with = "trained_number")]
            agent: Agent,
            #[serde(with = "base_name")]
            base: Agent,
        }
        let t: T = toml::from_str("agent = 3\nbase = \"nullspace\"").unwrap();
        assert_eq!((t.agent, t.base), (Agent::Hybrid, Agent::Nullspace));
        assert_eq!(
            toml::to_string(&T { agent: Agent::PureRl, base: Agent::Pinv }).unwrap(),
            "agent = 1\nbase = \"dls\"\n"
        );
        let e = toml::from_str::<T>("agent = 7\nbase = \"dls\"").err().unwrap().to_string();
        assert!(e.contains("agent = 7") && e.contains("evaluated, not trained"), "{e}");
        let e = toml::from_str::<T>("agent = 3\nbase = \"pinv\"").err().unwrap().to_string();
        assert!(e.contains("base = \"pinv\"") && e.contains("\"nullspace\""), "{e}");
    }
}

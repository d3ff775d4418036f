//! Evaluation on the fixed test episodes: the episodes, the metrics, the runner.

pub mod controller;
pub mod episodes;
pub mod escapes;
pub mod failures;
pub mod metrics;
pub mod pinv;
pub mod policy;
pub mod recording;
pub mod runner;

pub use episodes::test_episodes;
pub use escapes::EscapeSurvey;
pub use failures::FailureBreakdown;
pub use metrics::Metrics;
pub use runner::{evaluate, EpisodeFinals};

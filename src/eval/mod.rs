//! Evaluation on the fixed test episodes: the episodes, the metrics and the runner; the
//! controllers without learning (Agents 5–8, `pinv`) and trained policies (`trained`), each
//! on the same episodes; failure breakdowns and recordings.

pub mod controller;
pub mod episodes;
pub mod escapes;
pub mod failures;
pub mod metrics;
pub mod pinv;
pub mod recording;
pub mod runner;
pub mod trained;

pub use episodes::test_episodes;
pub use escapes::EscapeSurvey;
pub use failures::FailureBreakdown;
pub use metrics::Metrics;
pub use runner::{evaluate, EpisodeFinals};
pub use trained::FinalEval;

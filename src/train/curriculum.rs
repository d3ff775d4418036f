//! The curriculum schedule: start in region 1; every `eval_every` steps evaluate the
//! deterministic policy on episodes of the current region and move on when MAE and MJV are below
//! their thresholds; with self-collisions on, move on every `collision_every` steps instead.

use serde::{Deserialize, Serialize};

use crate::config::train::CurriculumSection;
use crate::workspace::regions::N_REGIONS;

/// Where the schedule stands.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Curriculum {
    /// Whether the schedule is used (agents 2 and 4); otherwise the region is always 4.
    pub enabled: bool,
    /// Current region (1–4).
    pub region: usize,
    /// Steps at which the next check happens.
    pub next_check: u64,
    /// Checks so far: (steps, region, MAE cm, MJV, moved on).
    pub history: Vec<(u64, usize, f64, f64, bool)>,
}

impl Curriculum {
    /// The schedule's start.
    pub fn new(enabled: bool, cfg: &CurriculumSection, collisions: bool) -> Self {
        let period = if collisions { cfg.collision_every } else { cfg.eval_every };
        Curriculum { enabled, region: if enabled { 1 } else { N_REGIONS }, next_check: period, history: Vec::new() }
    }

    /// Whether a check is due at `steps` (never once in the last region).
    pub fn due(&self, steps: u64) -> bool {
        self.enabled && self.region < N_REGIONS && steps >= self.next_check
    }

    /// Records a check's figures (ignored with collisions on) and advances the schedule; returns
    /// whether the region changed.
    pub fn check(&mut self, steps: u64, cfg: &CurriculumSection, collisions: bool, mae_cm: f64, mjv: f64) -> bool {
        let period = if collisions { cfg.collision_every } else { cfg.eval_every };
        let pass = collisions || (mae_cm < cfg.max_mae_cm && mjv < cfg.max_mjv);
        self.history.push((steps, self.region, mae_cm, mjv, pass));
        while self.next_check <= steps {
            self.next_check += period;
        }
        if pass {
            self.region += 1;
        }
        pass
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moves_on_only_when_both_thresholds_hold() {
        let cfg = CurriculumSection::default();
        let mut c = Curriculum::new(true, &cfg, false);
        assert!(!c.due(1_999_999) && c.due(2_000_000));
        assert!(!c.check(2_000_000, &cfg, false, 4.0, 0.2)); // MJV too high
        assert_eq!((c.region, c.next_check), (1, 4_000_000));
        assert!(c.check(4_100_000, &cfg, false, 4.0, 0.1));
        assert_eq!((c.region, c.next_check), (2, 6_000_000));
        let mut k = Curriculum::new(true, &cfg, true);
        assert_eq!(k.next_check, 3_000_000);
        assert!(k.check(3_000_000, &cfg, true, 99.0, 9.0));
        assert!(!Curriculum::new(false, &cfg, false).due(10_000_000));
    }
}

//! The evaluation metrics (the thesis's section 6.2), taken at the last step of each episode.

use serde::{Deserialize, Serialize};

/// Evaluation figures over a set of episodes.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct Metrics {
    /// Episodes evaluated.
    pub episodes: usize,
    /// Mean final distance (cm).
    pub mae_cm: f64,
    /// Root mean square final distance (cm).
    pub rmse_cm: f64,
    /// Share with final distance < 1 cm.
    pub sr_1cm: f64,
    /// Share with final distance < 5 cm.
    pub sr_5cm: f64,
    /// Mean final joint-velocity norm (rad/s).
    pub mjv: f64,
    /// Share with distance < 10 cm and angle < 30° (pose task).
    pub sr_10cm30: Option<f64>,
    /// Share with distance < 5 cm and angle < 10° (pose task).
    pub sr_5cm10: Option<f64>,
    /// Share of episodes that ended in a self-collision (collision-aware runs).
    pub collision_rate: Option<f64>,
    /// Mean final joint-velocity norm (rad/s) over the episodes that did not collide
    /// (collision-aware runs; none when every episode collided), so that it means one thing
    /// however collided episodes are read.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mjv_free: Option<f64>,
}

impl Metrics {
    /// Why these figures cannot be an evaluation's (shares outside [0, 1], negative or
    /// non-finite distances or speeds, no episodes), if they cannot; `pose` and `collisions`
    /// say which optional figures must be there.
    pub fn implausible(&self, pose: bool, collisions: bool) -> Option<String> {
        if self.episodes == 0 {
            return Some("0 episodes".into());
        }
        for (what, v) in [("mae_cm", self.mae_cm), ("rmse_cm", self.rmse_cm), ("mjv", self.mjv)] {
            if !(v.is_finite() && v >= 0.0) {
                return Some(format!("{what} = {v}: must be a finite number >= 0"));
            }
        }
        let shares = [("sr_1cm", Some(self.sr_1cm)), ("sr_5cm", Some(self.sr_5cm))].into_iter().chain([
            ("sr_10cm30", self.sr_10cm30),
            ("sr_5cm10", self.sr_5cm10),
            ("collision_rate", self.collision_rate),
        ]);
        for (what, v) in shares {
            if let Some(v) = v.filter(|v| !(0.0..=1.0).contains(v)) {
                return Some(format!("{what} = {v}: a share must lie in [0, 1]"));
            }
        }
        if self.sr_5cm10.is_some() != pose {
            return Some(format!("it is a {} evaluation, not a {} one", task(!pose), task(pose)));
        }
        if self.collision_rate.is_some() != collisions {
            return Some(format!(
                "it {} self-collisions, the table {}",
                if collisions { "ignores" } else { "counts" },
                if collisions { "counts them" } else { "ignores them" }
            ));
        }
        None
    }

    /// Metrics from final distances (m), joint speeds (rad/s), angles (rad) and collision flags;
    /// `pose` adds the orientation success rates, `collisions` the collision rate.
    pub fn from_finals(
        distance: &[f32],
        speed: &[f32],
        angle: &[f32],
        collided: &[bool],
        pose: bool,
        collisions: bool,
    ) -> Self {
        let n = distance.len().max(1) as f64;
        let share = |f: &dyn Fn(usize) -> bool| (0..distance.len()).filter(|&i| f(i)).count() as f64 / n;
        let d = |i: usize| distance[i] as f64;
        let deg = |i: usize| (angle[i] as f64).to_degrees();
        Metrics {
            episodes: distance.len(),
            mae_cm: 100.0 * (0..distance.len()).map(d).sum::<f64>() / n,
            rmse_cm: 100.0 * ((0..distance.len()).map(|i| d(i) * d(i)).sum::<f64>() / n).sqrt(),
            sr_1cm: share(&|i| d(i) < 0.01),
            sr_5cm: share(&|i| d(i) < 0.05),
            mjv: speed.iter().map(|&s| s as f64).sum::<f64>() / n,
            sr_10cm30: pose.then(|| share(&|i| d(i) < 0.10 && deg(i) < 30.0)),
            sr_5cm10: pose.then(|| share(&|i| d(i) < 0.05 && deg(i) < 10.0)),
            collision_rate: collisions.then(|| share(&|i| collided[i])),
            mjv_free: collisions.then(|| mean_where(speed, |i| !collided[i])).flatten(),
        }
    }
}

/// The mean of `x` over the indices `keep` accepts; none if it accepts none.
fn mean_where(x: &[f32], keep: impl Fn(usize) -> bool) -> Option<f64> {
    let kept: Vec<f64> = (0..x.len()).filter(|&i| keep(i)).map(|i| x[i] as f64).collect();
    (!kept.is_empty()).then(|| kept.iter().sum::<f64>() / kept.len() as f64)
}

/// The task's name.
fn task(pose: bool) -> &'static str {
    if pose {
        "pose"
    } else {
        "reach"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_computed_metrics() {
        let dist = [0.005, 0.03, 0.2, 0.0];
        let speed = [0.1, 0.2, 0.3, 0.4];
        let angle = [0.1f32.to_radians(), 20f32.to_radians(), 5f32.to_radians(), 40f32.to_radians()];
        let m = Metrics::from_finals(&dist, &speed, &angle, &[false, true, false, false], true, true);
        assert!((m.mae_cm - 100.0 * 0.235 / 4.0).abs() < 1e-6);
        let rmse = 100.0 * ((0.005f64.powi(2) + 0.03f64.powi(2) + 0.2f64.powi(2)) / 4.0).sqrt();
        assert!((m.rmse_cm - rmse).abs() < 1e-4);
        assert_eq!(m.sr_1cm, 0.5);
        assert_eq!(m.sr_5cm, 0.75);
        assert!((m.mjv - 0.25).abs() < 1e-6);
        assert_eq!(m.sr_10cm30, Some(0.5)); // episodes 0 and 1
        assert_eq!(m.sr_5cm10, Some(0.25)); // episode 0
        assert_eq!(m.collision_rate, Some(0.25));
        assert!((m.mjv_free.unwrap() - 0.8 / 3.0).abs() < 1e-6, "episodes 0, 2 and 3");
        let all = Metrics::from_finals(&dist[..1], &speed[..1], &angle[..1], &[true], false, true);
        assert_eq!(all.mjv_free, None, "every episode collided");
        assert_eq!(Metrics::from_finals(&dist, &speed, &angle, &[false; 4], false, false).mjv_free, None);
    }
}

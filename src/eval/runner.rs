//! Runs fixed episodes on any backend and collects each episode's final state.

use crate::backend::EnvBackend;
use crate::math::Real;

/// Final figures of each evaluated episode, in episode order.
#[derive(Clone, Debug, Default)]
pub struct EpisodeFinals {
    /// Final distance (m).
    pub distance: Vec<f32>,
    /// Final joint speed (rad/s).
    pub speed: Vec<f32>,
    /// Final orientation angle (rad).
    pub angle: Vec<f32>,
    /// Whether the episode ended in a self-collision.
    pub collided: Vec<bool>,
}

/// Runs one episode per environment from `starts`/`targets` (backend sized to match), choosing
/// actions with `act(obs, actions)`, and records each episode's first end.
pub fn evaluate(
    backend: &mut dyn EnvBackend,
    starts: &[u32],
    targets: &[u32],
    max_steps: u32,
    mut act: impl FnMut(&[Real], &mut Vec<Real>),
) -> EpisodeFinals {
    let n = backend.n_envs();
    assert_eq!(starts.len(), n, "one test episode per environment");
    backend.reset_to(starts, targets);
    let mut finals =
        EpisodeFinals { distance: vec![0.0; n], speed: vec![0.0; n], angle: vec![0.0; n], collided: vec![false; n] };
    let mut done = vec![false; n];
    let mut remaining = n;
    let mut actions = Vec::new();
    for _ in 0..max_steps {
        act(&backend.outputs().obs, &mut actions);
        backend.step(&actions);
        let o = backend.outputs();
        for e in 0..n {
            if !done[e] && (o.terminated[e] != 0 || o.truncated[e] != 0) {
                done[e] = true;
                remaining -= 1;
                finals.distance[e] = o.ends.distance[e];
                finals.speed[e] = o.ends.joint_speed[e];
                finals.angle[e] = o.ends.angle[e];
                finals.collided[e] = o.terminated[e] != 0;
            }
        }
        if remaining == 0 {
            break;
        }
    }
    finals
}

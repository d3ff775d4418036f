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
    /// Final joint positions, `dof` per episode.
    pub joints: Vec<Real>,
    /// The first step (1-based) after which the end-effector was within [`ARRIVAL_RADIUS`] of
    /// the target, if it ever was.
    pub arrival: Vec<Option<u32>>,
}

/// Radius (m) of [`EpisodeFinals::arrival`]: the SR@5cm radius.
pub const ARRIVAL_RADIUS: Real = 0.05;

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
    let layout = backend.layout();
    let (dof, dim) = (layout.dof, layout.dim());
    let mut finals = EpisodeFinals {
        distance: vec![0.0; n],
        speed: vec![0.0; n],
        angle: vec![0.0; n],
        collided: vec![false; n],
        joints: vec![0.0; n * dof],
        arrival: vec![None; n],
    };
    let mut done = vec![false; n];
    let mut remaining = n;
    let mut actions = Vec::new();
    for step in 1..=max_steps {
        act(&backend.outputs().obs, &mut actions);
        backend.step(&actions);
        let o = backend.outputs();
        for e in 0..n {
            if done[e] {
                continue;
            }
            let ended = o.terminated[e] != 0 || o.truncated[e] != 0;
            let obs = if ended { &o.ends.obs[e * dim..(e + 1) * dim] } else { &o.obs[e * dim..(e + 1) * dim] };
            if finals.arrival[e].is_none() && layout.distance(obs) < ARRIVAL_RADIUS {
                finals.arrival[e] = Some(step);
            }
            if ended {
                finals.joints[e * dof..(e + 1) * dof].copy_from_slice(&obs[..dof]);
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

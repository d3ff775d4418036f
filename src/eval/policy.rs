//! A trained policy as an evaluation controller: deterministic mean actions, clipped to the
//! joint velocity limits, with optional switching (inside the radius hybrid agents send zero
//! corrective velocity, i.e. the DLS velocity alone).

use crate::env::ObsLayout;
use crate::policy::actor_critic::output;
use crate::policy::{ActorCritic, MlpCache};

/// Clips each row of `actions` `(n, dof)` to ±`limits` `(dof,)`.
pub fn clip_actions(actions: &mut [f32], limits: &[f32]) {
    for row in actions.chunks_exact_mut(limits.len()) {
        for (a, l) in row.iter_mut().zip(limits) {
            *a = a.clamp(-l, *l);
        }
    }
}

/// Deterministic actions for `n` observations `obs` (the network reads `input`: the same
/// observations, normalised if the policy was trained so); `switching` is the radius (m) inside
/// which the action is zero.
#[allow(clippy::too_many_arguments)]
pub fn policy_actions(
    ac: &ActorCritic,
    input: &[f32],
    obs: &[f32],
    n: usize,
    layout: ObsLayout,
    limits: &[f32],
    switching: Option<f32>,
    cache: &mut MlpCache,
    actions: &mut Vec<f32>,
) {
    ac.forward_actor(input, n, cache);
    actions.clear();
    actions.extend_from_slice(output(cache));
    clip_actions(actions, limits);
    if let Some(radius) = switching {
        let (d, dim) = (layout.dof, layout.dim());
        for e in 0..n {
            if layout.distance(&obs[e * dim..(e + 1) * dim]) < radius {
                actions[e * d..(e + 1) * d].iter_mut().for_each(|a| *a = 0.0);
            }
        }
    }
}

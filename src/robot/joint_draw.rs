//! Uniform joint vectors of a chain: the draw that workspace sampling, the allowed-collision
//! matrix and the sphere model's agreement survey share, so each sees the same configurations.

use super::Chain;
use crate::math::{Real, MAX_DOF};
use crate::rng::{unit_f32, KeyedRng, Stream};

/// The joint vector of draw `i` (uniform within each joint's sampling range).
pub fn draw_joints(chain: &Chain, rng: &KeyedRng, i: u32) -> [Real; MAX_DOF] {
    let mut q = [0.0; MAX_DOF];
    for k in 0..chain.dof() {
        let w = rng.words(i, 0, Stream::Workspace as u32 + (k / 4) as u32)[k % 4];
        let (lo, hi) = chain.sample_range(k);
        q[k] = lo + (hi - lo) * unit_f32(w);
    }
    q
}

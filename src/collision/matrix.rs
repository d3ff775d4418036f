//! The allowed-collision matrix: the link pairs the self-collision test skips, found the way the
//! MoveIt setup assistant finds them — adjacent links, then, over many uniformly drawn
//! configurations, pairs that never touch and pairs that (almost) always touch by the exact
//! mesh test.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::exact::{links_intersect, Shapes};
use super::geometry::RobotGeometry;
use crate::kinematics::link_frames;
use crate::math::Iso;
use crate::rng::KeyedRng;
use crate::robot::{draw_joints, Chain};

/// Why a link pair is not tested.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Reason {
    /// The links sit on the same rigid body or on bodies joined by one joint.
    Adjacent,
    /// The pair never touched in the sampled configurations.
    Never,
    /// The pair touched in at least the `always` share of the sampled configurations.
    Always,
    /// The robot config says so (`[collision] allow`).
    Config,
}

/// A link pair the test skips.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AllowedPair {
    /// The two link names.
    #[serde(deserialize_with = "crate::io::fixed_array::exact")]
    pub links: [String; 2],
    /// Why.
    pub reason: Reason,
    /// Share of the sampled configurations in which the pair touched (for never/always).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub touch_rate: Option<f64>,
}

/// How the matrix is computed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MatrixOptions {
    /// Configurations drawn.
    pub samples: u32,
    /// A pair touching in at least this share of them is allowed as "always".
    pub always: f64,
    /// Seed of the draw.
    pub seed: u32,
}

impl Default for MatrixOptions {
    fn default() -> Self {
        MatrixOptions { samples: 20_000, always: 0.95, seed: 1 }
    }
}

/// Whether chain links `a` and `b` are on the same rigid body or on neighbouring bodies.
fn adjacent(chain: &Chain, a: u32, b: u32) -> bool {
    let body = |l: u32| chain.links[l as usize].after_joint.map_or(-1, |j| j as i64);
    (body(a) - body(b)).abs() <= 1
}

/// Every pair of links with geometry, as indices into `geometry.links`.
pub fn all_pairs(geometry: &RobotGeometry) -> Vec<[u32; 2]> {
    let n = geometry.links.len() as u32;
    (0..n).flat_map(|a| (a + 1..n).map(move |b| [a, b])).collect()
}

/// Computes the allowed pairs of `geometry` on `chain`, calling `progress` with the number of
/// configurations done now and then.
pub fn compute(
    chain: &Chain,
    geometry: &RobotGeometry,
    opts: &MatrixOptions,
    progress: &(dyn Fn(u64) + Sync),
) -> Vec<AllowedPair> {
    let name = |i: u32| geometry.links[i as usize].name.clone();
    let mut allowed = Vec::new();
    let mut sampled = Vec::new();
    for [a, b] in all_pairs(geometry) {
        if adjacent(chain, geometry.links[a as usize].link, geometry.links[b as usize].link) {
            allowed.push(AllowedPair { links: [name(a), name(b)], reason: Reason::Adjacent, touch_rate: None });
        } else {
            sampled.push([a, b]);
        }
    }
    let rng = KeyedRng { seed: opts.seed };
    let counts = (0..opts.samples)
        .into_par_iter()
        .fold(
            || (vec![0u32; sampled.len()], vec![Iso::IDENTITY; chain.links.len()]),
            |(mut counts, mut frames), i| {
                let q = draw_joints(chain, &rng, i);
                link_frames(chain, &q[..chain.dof()], &mut frames);
                for (c, &[a, b]) in counts.iter_mut().zip(&sampled) {
                    let (la, lb) = (&geometry.links[a as usize], &geometry.links[b as usize]);
                    *c += links_intersect(la, lb, &frames, Shapes::Mesh) as u32;
                }
                if i % 1000 == 999 {
                    progress(1000);
                }
                (counts, frames)
            },
        )
        .map(|(c, _)| c)
        .reduce(|| vec![0u32; sampled.len()], |a, b| a.iter().zip(&b).map(|(x, y)| x + y).collect());
    for (&[a, b], &c) in sampled.iter().zip(&counts) {
        let rate = c as f64 / opts.samples.max(1) as f64;
        let reason = if c == 0 {
            Reason::Never
        } else if rate >= opts.always {
            Reason::Always
        } else {
            continue;
        };
        allowed.push(AllowedPair { links: [name(a), name(b)], reason, touch_rate: Some(rate) });
    }
    allowed
}

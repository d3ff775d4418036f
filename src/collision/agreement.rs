//! How well the sphere model agrees with the exact mesh test: both run on the same uniformly
//! drawn configurations and the same tested link pairs; a missed collision is one the exact
//! test finds and the spheres do not, a false alarm the reverse. The convex-hull test is
//! measured against the mesh test the same way.

use rayon::prelude::*;
use serde::Serialize;

use super::exact::{links_intersect, Shapes};
use super::geometry::RobotGeometry;
use super::model::CollisionModel;
use crate::error::{Error, Result};
use crate::kinematics::link_frames;
use crate::math::Iso;
use crate::rng::KeyedRng;
use crate::robot::{draw_joints, Robot};

/// Counts over the drawn configurations.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Agreement {
    /// Configurations drawn.
    pub configs: u64,
    /// In collision by the exact test.
    pub exact_colliding: u64,
    /// In collision by the test compared with it.
    pub test_colliding: u64,
    /// Exact collision, the test free.
    pub missed: u64,
    /// The test collides, exact free.
    pub false_alarms: u64,
}

impl Agreement {
    /// Missed collisions per exact collision.
    pub fn missed_rate(&self) -> f64 {
        self.missed as f64 / self.exact_colliding.max(1) as f64
    }

    /// False alarms per collision-free configuration.
    pub fn false_alarm_rate(&self) -> f64 {
        self.false_alarms as f64 / (self.configs - self.exact_colliding).max(1) as f64
    }

    fn of(exact: bool, test: bool) -> Agreement {
        Agreement {
            configs: 1,
            exact_colliding: exact as u64,
            test_colliding: test as u64,
            missed: (exact && !test) as u64,
            false_alarms: (test && !exact) as u64,
        }
    }

    /// Configurations on which the two tests disagree, per configuration.
    pub fn disagreement_rate(&self) -> f64 {
        (self.missed + self.false_alarms) as f64 / self.configs.max(1) as f64
    }

    fn add(self, o: Agreement) -> Agreement {
        Agreement {
            configs: self.configs + o.configs,
            exact_colliding: self.exact_colliding + o.exact_colliding,
            test_colliding: self.test_colliding + o.test_colliding,
            missed: self.missed + o.missed,
            false_alarms: self.false_alarms + o.false_alarms,
        }
    }
}

/// The model's tested pairs as indices into `geometry.links`.
fn exact_pairs(robot: &Robot, geometry: &RobotGeometry, model: &CollisionModel) -> Result<Vec<[u32; 2]>> {
    let find = |name: &str| {
        geometry.links.iter().position(|l| l.name == name).map(|i| i as u32).ok_or_else(|| Error::Config {
            path: model.path.clone(),
            message: format!("the model tests link '{name}', which has no collision geometry in the reference URDF"),
        })
    };
    model.tested_pairs(robot).iter().map(|[a, b]| Ok([find(a)?, find(b)?])).collect()
}

/// The agreement over all tested pairs and pair by pair.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Comparison {
    /// Spheres against the mesh test, over whole configurations.
    pub total: Agreement,
    /// Spheres against the mesh test per tested link pair (names), in the model's pair order.
    pub pairs: Vec<([String; 2], Agreement)>,
    /// The convex-hull test against the mesh test, over whole configurations.
    pub hull: Agreement,
}

/// Compares the sphere model of `robot` and the hull test with the exact mesh test on
/// `geometry` over `configs` configurations drawn from `seed`, calling `progress` with the
/// number of configurations done now and then.
pub fn compare(
    robot: &Robot,
    geometry: &RobotGeometry,
    model: &CollisionModel,
    configs: u32,
    seed: u32,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Comparison> {
    let pairs = exact_pairs(robot, geometry, model)?;
    let chain = &robot.chain;
    let rng = KeyedRng { seed };
    let n = pairs.len();
    let add_all = |a: Vec<Agreement>, b: Vec<Agreement>| a.iter().zip(&b).map(|(x, y)| x.add(*y)).collect::<Vec<_>>();
    // Entry 0: whole configurations; entry 1 + p: pair p; entry 1 + n: the hull test.
    let counts = (0..configs)
        .into_par_iter()
        .fold(
            || (vec![Agreement::default(); n + 2], vec![Iso::IDENTITY; chain.links.len()]),
            |(mut acc, mut frames), i| {
                let q = draw_joints(chain, &rng, i);
                link_frames(chain, &q[..chain.dof()], &mut frames);
                let (mut any_exact, mut any_spheres, mut any_hull) = (false, false, false);
                for (p, &[a, b]) in pairs.iter().enumerate() {
                    let (la, lb) = (&geometry.links[a as usize], &geometry.links[b as usize]);
                    let exact = links_intersect(la, lb, &frames, Shapes::Mesh);
                    let spheres = model.spheres.pair_distance_at(p, &frames) < 0.0;
                    acc[1 + p] = acc[1 + p].add(Agreement::of(exact, spheres));
                    any_exact |= exact;
                    any_spheres |= spheres;
                    any_hull |= links_intersect(la, lb, &frames, Shapes::Hull);
                }
                acc[0] = acc[0].add(Agreement::of(any_exact, any_spheres));
                acc[1 + n] = acc[1 + n].add(Agreement::of(any_exact, any_hull));
                if i % 1000 == 999 {
                    progress(1000);
                }
                (acc, frames)
            },
        )
        .map(|(a, _)| a)
        .reduce(|| vec![Agreement::default(); n + 2], add_all);
    Ok(Comparison {
        total: counts[0],
        pairs: model.tested_pairs(robot).into_iter().zip(counts[1..=n].to_vec()).collect(),
        hull: counts[1 + n],
    })
}

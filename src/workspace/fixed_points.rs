//! A small fixed point set drawn from a sampled workspace (`[workspace] points_per_region`):
//! each curriculum region keeps `n` of its points, drawn once from the workspace's seed, and the
//! test episodes pair points of the last region's set. It has the shape of the thesis author's
//! point sets (36 points for the UR5, 999–7999 for the other arms) with this program's own
//! workspace, so that their size can be measured apart from their content.

use super::point_set::Episodes;
use super::regions::N_REGIONS;
use super::sample::Workspace;
use crate::error::{Error, Result};
use crate::eval::episodes::{N_TEST_EPISODES, TEST_SEED};
use crate::rng::{index, pcg4d, Stream};

/// Restricts each region of `ws` to `n` of its points (a partial shuffle keyed by `seed`) and
/// returns the 1000 test episodes drawn from the last region's; an error naming the key when a
/// region holds fewer than `n` points.
pub fn keep_fixed_points(ws: &mut Workspace, n: usize, seed: u32) -> Result<Episodes> {
    let mut sets = Vec::with_capacity(N_REGIONS);
    for r in 1..=N_REGIONS {
        let mut points = ws.region_indices(r);
        if points.len() < n {
            return Err(Error::InvalidValue {
                what: "workspace.points_per_region".into(),
                value: n.to_string(),
                valid: format!("at most the {} points of region {r} (or 0: all of them)", points.len()),
            });
        }
        for k in 0..n {
            let w = pcg4d(seed, r as u32, k as u32, Stream::FixedPoints as u32);
            let pick = k + index(w[0], (points.len() - k) as u32) as usize;
            points.swap(k, pick);
        }
        points.truncate(n);
        sets.push(points);
    }
    let last = sets[N_REGIONS - 1].clone();
    ws.region_sets = Some(sets);
    let len = last.len() as u32;
    Ok((0..N_TEST_EPISODES as u32)
        .map(|i| {
            let w = pcg4d(TEST_SEED, i, 0, Stream::TestEpisodes as u32);
            (last[index(w[0], len) as usize], last[index(w[1], len) as usize])
        })
        .unzip())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::load_robot;
    use crate::workspace::WorkspaceSpec;

    #[test]
    fn each_region_keeps_n_of_its_points_and_the_test_episodes_use_the_last_set() {
        let r = load_robot(concat!(env!("CARGO_MANIFEST_DIR"), "/robots/planar2")).unwrap();
        let spec = WorkspaceSpec::for_robot(&r.config, 5000, 3);
        let full = Workspace::sample(&r.chain, &spec, None);
        let mut ws = full.clone();
        let (starts, targets) = keep_fixed_points(&mut ws, 36, 3).unwrap();
        for reg in 1..=N_REGIONS {
            let set = ws.region_indices(reg);
            let all = full.region_indices(reg);
            assert_eq!(set.len(), 36);
            assert!(set.iter().all(|i| all.contains(i)), "region {reg}'s points come from the region");
            let mut unique = set.clone();
            unique.sort_unstable();
            unique.dedup();
            assert_eq!(unique.len(), 36, "no point twice");
        }
        let last = ws.region_indices(N_REGIONS);
        assert_eq!(starts.len(), N_TEST_EPISODES);
        assert!(starts.iter().chain(&targets).all(|i| last.contains(i)));
        let mut again = full.clone();
        assert_eq!(keep_fixed_points(&mut again, 36, 3).unwrap(), (starts, targets), "deterministic");
        let e = keep_fixed_points(&mut full.clone(), full.len() + 1, 3).unwrap_err().to_string();
        assert!(e.contains("workspace.points_per_region"), "{e}");
    }
}

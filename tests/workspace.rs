//! Workspace sampling, regions and the on-disk cache.

use reachrl::robot::load_robot;
use reachrl::workspace::cache::{cache_path, load_or_sample, CacheStatus};
use reachrl::workspace::{Workspace, WorkspaceSpec};

fn spec(samples: u32) -> WorkspaceSpec {
    let mut s = WorkspaceSpec::new([-0.1, 0.9]);
    s.samples = samples;
    s
}

#[test]
fn points_obey_the_filters_and_regions_nest() {
    let chain = load_robot("panda").unwrap().chain;
    let ws = Workspace::sample(&chain, &spec(20_000), None);
    assert!(ws.len() > 5_000, "kept {}", ws.len());
    let r = ws.rejected;
    assert_eq!(r.drawn, 20_000);
    assert_eq!(r.height + r.base_sphere + r.behind + ws.len() as u64, r.drawn);
    for (i, p) in ws.pos.iter().enumerate() {
        assert!(p[2] > -0.1 && p[2] < 0.9);
        assert!((p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt() >= 0.2);
        assert!(p[0] >= 0.0, "front half only");
        let angle = p[1].atan2(p[0]).abs().to_degrees();
        let limits = [20.0, 50.0, 70.0, 90.0];
        let region = ws.region[i] as usize;
        assert!(angle <= limits[region - 1] && (region == 1 || angle > limits[region - 2]));
    }
    let sizes: Vec<usize> = (1..=4).map(|r| ws.region_indices(r).len()).collect();
    assert!(sizes.windows(2).all(|w| w[0] < w[1]), "{sizes:?}");
    assert_eq!(sizes[3], ws.len());
}

#[test]
fn cache_round_trips_and_is_keyed_on_the_spec() {
    let chain = load_robot("ur5").unwrap().chain;
    let dir = tempfile::tempdir().unwrap();
    let (a, s1, path) = load_or_sample(&chain, &spec(5_000), None, dir.path()).unwrap();
    assert_eq!(s1, CacheStatus::Written);
    let (b, s2, _) = load_or_sample(&chain, &spec(5_000), None, dir.path()).unwrap();
    assert_eq!(s2, CacheStatus::Hit);
    assert_eq!((a.q, a.pos, a.quat, a.region, a.rejected), (b.q, b.pos, b.quat, b.region, b.rejected));
    assert_ne!(path, cache_path(dir.path(), &chain, &spec(5_001), None));
    // A damaged cache file is not trusted: it is sampled again and rewritten.
    std::fs::write(&path, b"not a safetensors file").unwrap();
    let (_, s3, _) = load_or_sample(&chain, &spec(5_000), None, dir.path()).unwrap();
    assert_eq!(s3, CacheStatus::Written);
}

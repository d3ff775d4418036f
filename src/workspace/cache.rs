//! The on-disk workspace cache: one safetensors file per (chain, sampling spec), named by a hash
//! of both, so a changed URDF or spec never reads stale points. Tensors: `q` [N, dof], `pos`
//! `[N, 3]`, `quat` `[N, 4]` (x, y, z, w), `region` `[N]` (u8); metadata holds the rejection counts.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use super::regions::N_REGIONS;
use super::sample::{Rejections, Workspace, WorkspaceSpec, MIN_REGION_POINTS};
use crate::collision::SphereModel;
use crate::error::{Error, Result};
use crate::io::tensors::{write_tensors, OwnedTensor, TensorFile};
use crate::rng::fnv1a64;
use crate::robot::Chain;

const FORMAT: &str = "reachrl-workspace-2";

/// Whether a workspace came from the cache or was sampled now.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CacheStatus {
    /// Read from the cache file.
    Hit,
    /// Sampled and written to the cache file.
    Written,
}

/// Hash of everything the sampled points depend on.
pub fn cache_key(chain: &Chain, spec: &WorkspaceSpec, collision: Option<&SphereModel>) -> u64 {
    let mut b: Vec<u8> = FORMAT.as_bytes().to_vec();
    let mut push = |v: f32| b.extend_from_slice(&v.to_le_bytes());
    for o in chain.origins.iter().chain(std::iter::once(&chain.ee_offset)) {
        o.to_cols_array().iter().for_each(|&v| push(v));
    }
    for j in &chain.joints {
        push(j.kind as u8 as f32);
        push(j.lower);
        push(j.upper);
    }
    spec.z_range.iter().for_each(|&v| push(v));
    push(spec.min_radius);
    spec.regions.angles_deg.iter().for_each(|&v| push(v));
    b.extend_from_slice(&spec.seed.to_le_bytes());
    b.extend_from_slice(&spec.samples.to_le_bytes());
    if let Some(m) = collision {
        b.extend_from_slice(&m.fingerprint().to_le_bytes());
    }
    fnv1a64(&b)
}

/// The cache file for `chain` under `dir`.
pub fn cache_path(dir: &Path, chain: &Chain, spec: &WorkspaceSpec, collision: Option<&SphereModel>) -> PathBuf {
    keyed_path(dir, chain, cache_key(chain, spec, collision))
}

fn keyed_path(dir: &Path, chain: &Chain, key: u64) -> PathBuf {
    dir.join("workspace").join(format!("{}-{key:016x}.safetensors", chain.name))
}

/// Reads the workspace from the cache, or samples and caches it; refuses a sampling that would
/// not fit in memory and a workspace whose main region holds too few points.
pub fn load_or_sample(
    chain: &Chain,
    spec: &WorkspaceSpec,
    collision: Option<&SphereModel>,
    dir: &Path,
) -> Result<(Workspace, CacheStatus, PathBuf)> {
    let key = cache_key(chain, spec, collision);
    let path = keyed_path(dir, chain, key);
    if path.is_file() {
        match read(&path, chain, key) {
            Ok(ws) => {
                ws.checked_region(&chain.name, N_REGIONS, MIN_REGION_POINTS)?;
                return Ok((ws, CacheStatus::Hit, path));
            }
            Err(e) => eprintln!("warning: ignoring unusable workspace cache ({e}); sampling again"),
        }
    }
    crate::memory::check(
        || format!("sampling {} joint vectors of robot '{}'", spec.samples, chain.name),
        Workspace::sampling_bytes(spec.samples, chain.dof()),
        "lower --samples (workspace.samples in a training config)",
    )?;
    let ws = Workspace::sample(chain, spec, collision);
    // Every command draws its episodes or targets from the main workspace: an empty one (a
    // height range no point reaches) is an error here, not an index out of bounds later.
    ws.checked_region(&chain.name, N_REGIONS, MIN_REGION_POINTS)?;
    write(&path, chain, spec, key, &ws)?;
    Ok((ws, CacheStatus::Written, path))
}

fn write(path: &Path, chain: &Chain, spec: &WorkspaceSpec, key: u64, ws: &Workspace) -> Result<()> {
    let n = ws.len();
    let flat = |v: &[[f32; 3]]| v.iter().flatten().copied().collect::<Vec<f32>>();
    let quat: Vec<f32> = ws.quat.iter().flatten().copied().collect();
    let tensors = [
        OwnedTensor::f32("q", vec![n, ws.dof], &ws.q),
        OwnedTensor::f32("pos", vec![n, 3], &flat(&ws.pos)),
        OwnedTensor::f32("quat", vec![n, 4], &quat),
        OwnedTensor::u8("region", vec![n], &ws.region),
    ];
    let r = ws.rejected;
    let meta: HashMap<String, String> = [
        ("format", FORMAT.to_owned()),
        ("key", format!("{key:016x}")),
        ("robot", chain.name.clone()),
        ("joints", chain.joint_names()),
        ("spec", serde_json::to_string(spec).unwrap_or_default()),
        ("drawn", r.drawn.to_string()),
        ("rejected_height", r.height.to_string()),
        ("rejected_base_sphere", r.base_sphere.to_string()),
        ("rejected_behind", r.behind.to_string()),
        ("rejected_collision", r.collision.to_string()),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_owned(), v))
    .collect();
    write_tensors(path, &tensors, meta)
}

fn read(path: &Path, chain: &Chain, key: u64) -> Result<Workspace> {
    let f = TensorFile::read(path)?;
    let meta = f.metadata()?;
    let bad = |message: String| Error::BadData { path: path.to_owned(), message };
    let want = format!("{key:016x}");
    if meta.get("key") != Some(&want) {
        return Err(bad(format!("cache key {:?} does not match {want}", meta.get("key"))));
    }
    let count = |k: &str| -> Result<u64> {
        meta.get(k).and_then(|v| v.parse().ok()).ok_or_else(|| bad(format!("metadata '{k}' missing or not a number")))
    };
    let n = f.shape("region")?.first().copied().unwrap_or(0);
    let dof = chain.dof();
    let pos = f.f32("pos", &[n, 3])?;
    let quat = f.f32("quat", &[n, 4])?;
    Ok(Workspace {
        dof,
        q: f.f32("q", &[n, dof])?,
        pos: pos.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
        quat: quat.chunks_exact(4).map(|c| [c[0], c[1], c[2], c[3]]).collect(),
        region: f.u8("region", &[n])?,
        rejected: Rejections {
            drawn: count("drawn")?,
            height: count("rejected_height")?,
            base_sphere: count("rejected_base_sphere")?,
            behind: count("rejected_behind")?,
            collision: count("rejected_collision")?,
        },
        region_sets: None,
    })
}

//! A robot's collision model at run time: the stored sphere model (the file its config names,
//! else one fitted to its URDF's own collision geometry and cached under a hash of that
//! geometry), the allowed-collision matrix with the config's overrides applied, and the
//! batched sphere test built from them.

use std::path::{Path, PathBuf};

use super::fit::FitOptions;
use super::geometry::RobotGeometry;
use super::matrix::{AllowedPair, MatrixOptions, Reason};
use super::model_file::ModelFile;
use super::spheres::{Sphere, SphereModel, MAX_LINKS, MAX_SPHERES};
use crate::error::{Error, Result};
use crate::io::atomic::write_atomic;
use crate::io::task_bar::task_bar;
use crate::rng::fnv1a64;
use crate::robot::Robot;

/// A robot's self-collision model.
#[derive(Clone, Debug)]
pub struct CollisionModel {
    /// Where it came from (a model file or a cache entry).
    pub path: PathBuf,
    /// The stored model.
    pub file: ModelFile,
    /// The allowed pairs in force: the file's plus the config's `allow`, less its `check`.
    pub allowed: Vec<AllowedPair>,
    /// The batched sphere test.
    pub spheres: SphereModel,
}

fn same_pair(p: &[String; 2], a: &str, b: &str) -> bool {
    (p[0] == a && p[1] == b) || (p[0] == b && p[1] == a)
}

impl CollisionModel {
    /// The model of `robot`: its config's model file, else fitted and cached under `cache_dir`.
    pub fn for_robot(robot: &Robot, cache_dir: &Path) -> Result<Self> {
        let (path, file) = match &robot.collision_model {
            Some((path, text)) => (path.clone(), ModelFile::parse(text, path)?),
            None => fitted_and_cached(robot, cache_dir)?,
        };
        Self::from_file(robot, path, file)
    }

    /// Builds the test from a stored model, checking its link names against the chain.
    pub fn from_file(robot: &Robot, path: PathBuf, file: ModelFile) -> Result<Self> {
        let chain = &robot.chain;
        let links: Vec<&str> = chain.links.iter().map(|l| l.name.as_str()).collect();
        let index = |name: &str, what: &str, at: &Path| {
            links.iter().position(|l| *l == name).map(|i| i as u32).ok_or_else(|| Error::Config {
                path: at.to_owned(),
                message: format!(
                    "{what} names link '{name}', which is not on the chain; links are: {}",
                    links.join(", ")
                ),
            })
        };
        let cfg_path = robot.config_path.clone().unwrap_or_else(|| robot.urdf_path.clone());
        let mut allowed = file.allowed.clone();
        for [a, b] in &robot.config.collision.allow {
            index(a, "[collision] allow", &cfg_path)?;
            index(b, "[collision] allow", &cfg_path)?;
            allowed.push(AllowedPair { links: [a.clone(), b.clone()], reason: Reason::Config, touch_rate: None });
        }
        for [a, b] in &robot.config.collision.check {
            index(a, "[collision] check", &cfg_path)?;
            index(b, "[collision] check", &cfg_path)?;
            allowed.retain(|p| !same_pair(&p.links, a, b));
        }
        let mut groups = Vec::new();
        for l in &file.links {
            let spheres = l.spheres.iter().map(|s| Sphere { center: [s[0], s[1], s[2]], radius: s[3] }).collect();
            groups.push((index(&l.link, "the model", &path)?, spheres));
        }
        let mut pairs = Vec::new();
        for (i, a) in file.links.iter().enumerate() {
            for b in &file.links[i + 1..] {
                if !allowed.iter().any(|p| same_pair(&p.links, &a.link, &b.link)) {
                    pairs.push([index(&a.link, "the model", &path)?, index(&b.link, "the model", &path)?]);
                }
            }
        }
        let total: usize = file.links.iter().map(|l| l.spheres.len()).sum();
        if file.links.len() > MAX_LINKS || total > MAX_SPHERES || robot.chain.links.len() > MAX_LINKS {
            return Err(Error::Config {
                path: path.clone(),
                message: format!(
                    "the model has {} links with {total} spheres on a chain of {} links; at most {MAX_LINKS} links and {MAX_SPHERES} spheres are supported",
                    file.links.len(),
                    robot.chain.links.len()
                ),
            });
        }
        let spheres = SphereModel::new(groups, &pairs);
        if spheres.pairs.is_empty() {
            eprintln!(
                "warning: robot '{}': the allowed-collision matrix allows every link pair, so no self-collision can be found",
                chain.name
            );
        }
        Ok(CollisionModel { path, file, allowed, spheres })
    }

    /// The sphere test of `robot` when `wanted` (a collision-aware task), shared by the
    /// environments that use it.
    pub fn spheres_if(wanted: bool, robot: &Robot, cache_dir: &Path) -> Result<Option<std::sync::Arc<SphereModel>>> {
        if !wanted {
            return Ok(None);
        }
        Ok(Some(std::sync::Arc::new(Self::for_robot(robot, cache_dir)?.spheres)))
    }

    /// The tested link pairs by name.
    pub fn tested_pairs(&self, robot: &Robot) -> Vec<[String; 2]> {
        let name = |g: u32| robot.chain.links[self.spheres.groups[g as usize].link as usize].name.clone();
        self.spheres.pairs.iter().map(|&[a, b]| [name(a), name(b)]).collect()
    }
}

/// Hash of the chain's links and every collision element, mesh bytes included.
fn geometry_key(robot: &Robot, fit: &FitOptions, matrix: &MatrixOptions) -> Result<u64> {
    let mut b = format!("reachrl-collision-2 {:?} {:?} {:?}", robot.chain, robot.collision, (fit, matrix)).into_bytes();
    for (_, file) in robot.collision_meshes() {
        b.extend(std::fs::read(file).map_err(|e| Error::reading(file, e))?);
    }
    Ok(fnv1a64(&b))
}

fn fitted_and_cached(robot: &Robot, cache_dir: &Path) -> Result<(PathBuf, ModelFile)> {
    let (fit, matrix) = (FitOptions::default(), MatrixOptions::default());
    let key = geometry_key(robot, &fit, &matrix)?;
    let path = cache_dir.join("collision").join(format!("{}-{key:016x}.toml", robot.chain.name));
    if let Ok(text) = std::fs::read_to_string(&path) {
        match ModelFile::parse(&text, &path) {
            Ok(m) => return Ok((path, m)),
            Err(e) => eprintln!("warning: ignoring unusable collision model cache ({e}); fitting again"),
        }
    }
    let (geometry, _) = RobotGeometry::from_robot(robot)?;
    if geometry.links.is_empty() {
        return Err(Error::Config {
            path: robot.urdf_path.clone(),
            message: "no link of the chain has <collision> geometry, which self-collision checks need; add <collision> elements or name a model in [collision] model".to_owned(),
        });
    }
    let started = std::time::Instant::now();
    let bar =
        task_bar(&format!("fitting the collision model of '{}' (cached in {})", robot.chain.name, path.display()), 1);
    let file = ModelFile::fit(&robot.chain, &geometry, &robot.urdf_path.display().to_string(), &fit, &matrix, &bar);
    bar.finish_and_clear();
    eprintln!("fitted the collision model of '{}' in {:.1} s", robot.chain.name, started.elapsed().as_secs_f64());
    write_atomic(&path, file.to_toml().as_bytes())?;
    Ok((path, file))
}

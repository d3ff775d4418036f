//! Loads a robot from what `--robot` names: a shipped robot, a directory holding `robot.toml`,
//! a `robot.toml` file, or a bare URDF.

use std::path::{Path, PathBuf};

use super::collision_element::{CollisionElement, CollisionGeometry};
use super::config::RobotConfig;
use super::mesh_path::MeshResolver;
use super::shipped;
use super::urdf_adapter::{build_chain, pose, MAX_MAGNITUDE};
use super::Chain;
use crate::error::{Error, Result};

/// A loaded robot: its config, its chain and the collision geometry of its URDF.
#[derive(Clone, Debug)]
pub struct Robot {
    /// The robot config (given or derived for a bare URDF).
    pub config: RobotConfig,
    /// The flat chain from base to end-effector.
    pub chain: Chain,
    /// Where the URDF came from (`<embedded>/...` for shipped robots).
    pub urdf_path: PathBuf,
    /// Off-chain movable joints and their held values.
    pub held_joints: Vec<(String, f64)>,
    /// Every `<collision>` element of the URDF, mesh paths resolved.
    pub collision: Vec<CollisionElement>,
    /// The collision model file the config names, and its text.
    pub collision_model: Option<(PathBuf, String)>,
    /// The robot config file (`None` for a bare URDF).
    pub config_path: Option<PathBuf>,
    /// The URDF's text (the robot description recordings carry).
    pub urdf_text: String,
}

impl Robot {
    /// (link, resolved file) for every collision mesh.
    pub fn collision_meshes(&self) -> impl Iterator<Item = (&str, &Path)> {
        self.collision.iter().filter_map(|c| match &c.geometry {
            CollisionGeometry::Mesh { file, .. } => Some((c.link.as_str(), file.as_path())),
            _ => None,
        })
    }
}

/// Loads the robot `spec` names (see the module doc).
pub fn load_robot(spec: &str) -> Result<Robot> {
    if let Some(r) = shipped::find(spec) {
        let cfg_path = PathBuf::from(format!("<embedded>/robots/{}/robot.toml", r.name));
        let cfg = RobotConfig::from_toml(r.config, &cfg_path)?;
        let dir = PathBuf::from(format!("<embedded>/robots/{}", r.name));
        let urdf_path = dir.join(&cfg.urdf);
        let model = cfg.collision.model.as_ref().map(|m| (dir.join(m), r.collision.to_owned()));
        let mut robot = from_urdf_text(r.urdf, &urdf_path, cfg, None)?;
        robot.collision_model = model;
        robot.config_path = Some(cfg_path);
        return Ok(robot);
    }
    let p = Path::new(spec);
    if p.is_dir() {
        return from_config_file(&p.join("robot.toml"));
    }
    if p.is_file() {
        return match p.extension().and_then(|e| e.to_str()) {
            Some("toml") => from_config_file(p),
            _ => from_bare_urdf(p),
        };
    }
    let hint = crate::io::did_you_mean::hint(spec, shipped::SHIPPED.iter().map(|r| r.name));
    Err(Error::UnknownRobot { name: spec.to_owned(), shipped: shipped::names(), hint })
}

fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| Error::reading(path, e))
}

fn from_config_file(cfg_path: &Path) -> Result<Robot> {
    let mut cfg = RobotConfig::from_toml(&read(cfg_path)?, cfg_path)?;
    let dir = cfg_path.parent().unwrap_or(Path::new("."));
    for root in cfg.package_roots.values_mut() {
        *root = dir.join(&*root);
    }
    let urdf_path = dir.join(&cfg.urdf);
    let text = read(&urdf_path)?;
    let roots = cfg.package_roots.clone();
    let model = match &cfg.collision.model {
        Some(m) => Some((dir.join(m), read(&dir.join(m))?)),
        None => None,
    };
    let mut robot = from_urdf_text(&text, &urdf_path, cfg, Some(MeshResolver::new(&urdf_path, roots)))?;
    robot.collision_model = model;
    robot.config_path = Some(cfg_path.to_owned());
    Ok(robot)
}

/// The `<collision>` elements of the URDF file `urdf`, mesh paths resolved against its
/// directory and `ROS_PACKAGE_PATH`: the geometry `reachrl collision fit --geometry` fits.
pub fn read_collision_elements(urdf: &Path) -> Result<Vec<CollisionElement>> {
    let parsed = parse_urdf(&read(urdf)?, urdf)?;
    collision_elements(&parsed, urdf, Some(&MeshResolver::new(urdf, Default::default())))
}

fn parse_urdf(text: &str, path: &Path) -> Result<urdf_rs::Robot> {
    urdf_rs::read_from_string(text).map_err(|e| Error::UrdfSyntax { path: path.to_owned(), message: e.to_string() })
}

fn from_bare_urdf(urdf_path: &Path) -> Result<Robot> {
    let text = read(urdf_path)?;
    let parsed = parse_urdf(&text, urdf_path)?;
    let children: std::collections::HashSet<&str> = parsed.joints.iter().map(|j| j.child.link.as_str()).collect();
    let parents: std::collections::HashSet<&str> = parsed.joints.iter().map(|j| j.parent.link.as_str()).collect();
    let roots: Vec<&str> = parsed.links.iter().map(|l| l.name.as_str()).filter(|n| !children.contains(n)).collect();
    let leaves: Vec<&str> = parsed.links.iter().map(|l| l.name.as_str()).filter(|n| !parents.contains(n)).collect();
    let (root, leaf) = match (roots.as_slice(), leaves.as_slice()) {
        ([root], [leaf]) => (root.to_string(), leaf.to_string()),
        _ => {
            return Err(Error::Config {
                path: urdf_path.to_owned(),
                message: format!(
                    "a bare URDF needs one root and one leaf link to pick the chain; found roots [{}] and leaves [{}]: write a robot.toml naming base_link and ee_link",
                    roots.join(", "),
                    leaves.join(", ")
                ),
            })
        }
    };
    let name = urdf_path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| parsed.name.clone());
    let cfg = RobotConfig::for_bare_urdf(name, urdf_path.to_owned(), root, leaf);
    let resolver = MeshResolver::new(urdf_path, Default::default());
    assemble(parsed, &text, urdf_path, cfg, Some(resolver))
}

fn from_urdf_text(text: &str, urdf_path: &Path, cfg: RobotConfig, resolver: Option<MeshResolver>) -> Result<Robot> {
    let parsed = parse_urdf(text, urdf_path)?;
    assemble(parsed, text, urdf_path, cfg, resolver)
}

fn assemble(
    parsed: urdf_rs::Robot,
    text: &str,
    urdf_path: &Path,
    cfg: RobotConfig,
    resolver: Option<MeshResolver>,
) -> Result<Robot> {
    let built = build_chain(&parsed, &cfg, urdf_path)?;
    let collision = collision_elements(&parsed, urdf_path, resolver.as_ref())?;
    Ok(Robot {
        config: cfg,
        chain: built.chain,
        urdf_path: urdf_path.to_owned(),
        held_joints: built.held_joints,
        collision,
        collision_model: None,
        config_path: None,
        urdf_text: text.to_owned(),
    })
}

fn collision_elements(
    parsed: &urdf_rs::Robot,
    urdf_path: &Path,
    resolver: Option<&MeshResolver>,
) -> Result<Vec<CollisionElement>> {
    let mut collision = Vec::new();
    for link in &parsed.links {
        for c in &link.collision {
            let (xyz, rpy) = (c.origin.xyz.0, c.origin.rpy.0);
            if !xyz.iter().chain(&rpy).all(|v| v.is_finite() && v.abs() <= MAX_MAGNITUDE) {
                return Err(Error::BadGeometry {
                    path: urdf_path.to_owned(),
                    link: link.name.clone(),
                    what: format!(
                        "<collision><origin> xyz {xyz:?} rpy {rpy:?}: values must be finite, within ±{MAX_MAGNITUDE} (m, rad)"
                    ),
                });
            }
            let geometry = match &c.geometry {
                urdf_rs::Geometry::Box { size } => CollisionGeometry::Box { size: size.0 },
                urdf_rs::Geometry::Cylinder { radius, length } => {
                    CollisionGeometry::Cylinder { radius: *radius, length: *length }
                }
                urdf_rs::Geometry::Capsule { radius, length } => {
                    CollisionGeometry::Capsule { radius: *radius, length: *length }
                }
                urdf_rs::Geometry::Sphere { radius } => CollisionGeometry::Sphere { radius: *radius },
                urdf_rs::Geometry::Mesh { filename, scale } => {
                    let Some(r) = resolver else {
                        return Err(Error::Config {
                            path: urdf_path.to_owned(),
                            message: format!(
                                "link '{}': embedded robots cannot reference mesh '{filename}'",
                                link.name
                            ),
                        });
                    };
                    CollisionGeometry::Mesh {
                        filename: filename.clone(),
                        file: r.resolve(&link.name, filename)?,
                        scale: scale.map_or([1.0; 3], |s| s.0),
                    }
                }
            };
            collision.push(CollisionElement { link: link.name.clone(), origin: pose(&c.origin), geometry });
        }
    }
    Ok(collision)
}

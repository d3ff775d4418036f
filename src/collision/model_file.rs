//! The stored collision model of a robot (`collision.toml` beside the URDF, or a cache entry):
//! the fitted spheres of each link, in the link frame, and the allowed-collision matrix, with
//! the options that produced them. `reachrl collision fit` writes it.

use std::path::Path;

use indicatif::ProgressBar;
use serde::{Deserialize, Serialize};

use super::fit::{fit_link, FitOptions, FitQuality};
use super::geometry::RobotGeometry;
use super::matrix::{compute, AllowedPair, MatrixOptions};
use crate::error::{Error, Result};
use crate::robot::Chain;

/// The fitted spheres of one link.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkSpheres {
    /// The URDF link name.
    pub link: String,
    /// Spheres `[x, y, z, radius]` in the link frame (m).
    #[serde(deserialize_with = "crate::io::fixed_array::exact_each")]
    pub spheres: Vec<[f32; 4]>,
    /// How well they cover the link's surface.
    pub quality: FitQuality,
}

/// Contents of a collision model file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// The robot the model was fitted for.
    pub robot: String,
    /// The URDF whose collision geometry was fitted.
    pub geometry: String,
    /// The fit options.
    pub fit: FitOptions,
    /// The allowed-collision matrix options.
    pub matrix: MatrixOptions,
    /// Spheres per link with geometry, in chain order.
    pub links: Vec<LinkSpheres>,
    /// Link pairs the test skips, and why.
    pub allowed: Vec<AllowedPair>,
}

/// The largest sphere coordinate or radius (m) a model file may hold: far beyond any arm, so a
/// larger one is a damaged or mistaken file.
pub const MAX_EXTENT: f32 = 100.0;

impl ModelFile {
    /// Fits spheres to every link of `geometry` and computes the allowed-collision matrix,
    /// advancing `bar` by one per link fitted and one per 1000 matrix configurations (its
    /// length is set here).
    pub fn fit(
        chain: &Chain,
        geometry: &RobotGeometry,
        source: &str,
        fit: &FitOptions,
        matrix: &MatrixOptions,
        bar: &ProgressBar,
    ) -> ModelFile {
        use rayon::prelude::*;
        bar.set_length(geometry.links.len() as u64 + u64::from(matrix.samples / 1000));
        let links = geometry
            .links
            .par_iter()
            .map(|l| {
                let (spheres, quality) = fit_link(l, fit);
                bar.inc(1);
                LinkSpheres { link: l.name.clone(), spheres, quality }
            })
            .collect();
        let allowed = compute(chain, geometry, matrix, &|n| bar.inc(n / 1000));
        ModelFile { robot: chain.name.clone(), geometry: source.to_owned(), fit: *fit, matrix: *matrix, links, allowed }
    }

    /// Parses a model file; `path` names it in errors. Sphere centres and radii must be finite,
    /// radii positive, and every value within [`MAX_EXTENT`] of the link frame.
    pub fn parse(text: &str, path: &Path) -> Result<Self> {
        let m: ModelFile = toml::from_str(text).map_err(|e| Error::Config {
            path: path.to_owned(),
            message: crate::io::did_you_mean::with_hint(&e.to_string()),
        })?;
        for (k, l) in m.links.iter().enumerate() {
            if m.links[..k].iter().any(|o| o.link == l.link) {
                return Err(Error::Config {
                    path: path.to_owned(),
                    message: format!("link '{}' appears twice in [[links]]; give each link one entry", l.link),
                });
            }
            for (i, s) in l.spheres.iter().enumerate() {
                let sane = s.iter().all(|v| v.is_finite() && v.abs() <= MAX_EXTENT) && s[3] > 0.0;
                if !sane {
                    return Err(Error::Config {
                        path: path.to_owned(),
                        message: format!(
                            "link '{}' sphere {i} = {s:?}: centre and radius must be finite, within ±{MAX_EXTENT} m, radius > 0",
                            l.link
                        ),
                    });
                }
            }
        }
        Ok(m)
    }

    /// The file's TOML text, with a header saying what wrote it.
    pub fn to_toml(&self) -> String {
        let body = toml::to_string(self).expect("a collision model always serialises to TOML");
        format!(
            "# Self-collision model of '{}': spheres fitted to the collision geometry of {}\n# and the allowed-collision matrix. Written by `reachrl collision fit`.\n\n{body}",
            self.robot, self.geometry
        )
    }
}

//! Curriculum regions: front slices about +x, symmetric in y, each containing the previous one.

use serde::{Deserialize, Serialize};

use crate::math::Real;

/// Number of curriculum regions; the last one is the main workspace.
pub const N_REGIONS: usize = 4;

/// The opening angles of the regions.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RegionSpec {
    /// Full opening angle of each region in degrees, increasing, the last at most 360.
    pub angles_deg: [Real; N_REGIONS],
}

impl Default for RegionSpec {
    fn default() -> Self {
        RegionSpec { angles_deg: [40.0, 100.0, 140.0, 180.0] }
    }
}

impl RegionSpec {
    /// The smallest region (1-based) whose slice contains horizontal position (x, y), or `None`
    /// when the point lies outside the largest slice.
    #[inline]
    pub fn region_of(&self, x: Real, y: Real) -> Option<u8> {
        let angle = y.atan2(x).abs().to_degrees();
        self.angles_deg.iter().position(|&a| angle <= 0.5 * a).map(|i| i as u8 + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regions_nest_by_angle() {
        let r = RegionSpec::default();
        assert_eq!(r.region_of(1.0, 0.0), Some(1));
        assert_eq!(r.region_of(1.0, 0.3), Some(1)); // 16.7°
        assert_eq!(r.region_of(1.0, -0.5), Some(2)); // 26.6°
        assert_eq!(r.region_of(1.0, 2.0), Some(3)); // 63.4°
        assert_eq!(r.region_of(0.01, -1.0), Some(4)); // 89.4°
        assert_eq!(r.region_of(-0.01, 1.0), None); // behind
    }
}

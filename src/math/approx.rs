//! `sin_cos`, `exp` and `atan2` for SIMD lanes, from basic lane operations: Cody–Waite range
//! reduction and the minimax polynomials of Cephes' single-precision `sinf`, `cosf`, `expf` and
//! `atanf`, branch-free (each lane selects its case).
//!
//! Error against std's `f32` functions (measured by the tests below, without FMA): sin/cos ≤ 6e-8
//! absolute for |x| ≤ 20 rad, exp ≤ 1.2e-7 relative, atan2 ≤ 4.8e-7 absolute (2 ulp of π; the
//! hot loop only asks for angles in [0, π/2]). The `f32` lane keeps std's functions; these are
//! for the lanes that have no libm.

// The coefficients are quoted as Cephes prints them; f32 rounds them once.
#![allow(clippy::excessive_precision)]

use super::lane::Lane;
use super::Real;

/// Sine and cosine. Accurate for |x| up to ~10⁴ (beyond, the three-part reduction of π/2 loses
/// bits); joint angles stay within a few turns.
#[inline(always)]
pub fn sin_cos<L: Lane>(x: L) -> (L, L) {
    // π/2 in three parts whose products with small integers are exact.
    const PIO2: [Real; 3] = [1.5703125, 4.837512969970703125e-4, 7.54978995489188216e-8];
    let c = L::splat;
    let k = (x * c(std::f32::consts::FRAC_2_PI)).round();
    let r = k.neg_mul_add(c(PIO2[2]), k.neg_mul_add(c(PIO2[1]), k.neg_mul_add(c(PIO2[0]), x)));
    let z = r * r;
    let sin_r = (z * r).mul_add(c(-1.9515295891e-4).mul_add(z, c(8.3321608736e-3)).mul_add(z, c(-1.6666654611e-1)), r);
    let cos_r = (z * z).mul_add(
        c(2.443315711809948e-5).mul_add(z, c(-1.388731625493765e-3)).mul_add(z, c(4.166664568298827e-2)),
        c(-0.5).mul_add(z, c(1.0)),
    );
    // Quadrant k mod 4 picks (sin, cos) = (s, c), (c, −s), (−s, −c), (−c, s).
    let quadrant = k - c(4.0) * (k * c(0.25)).floor();
    let half = k * c(0.5);
    let odd = half.floor().lt(half);
    let sin_negative = c(1.5).lt(quadrant);
    let cos_negative = (quadrant - c(1.5)).abs().lt(c(1.0));
    let (s, co) = (L::select(odd, cos_r, sin_r), L::select(odd, sin_r, cos_r));
    (L::select(sin_negative, -s, s), L::select(cos_negative, -co, co))
}

/// `e^x`; results below 2⁻¹²⁶ flush to zero, above `f32::MAX` become ∞.
#[inline(always)]
pub fn exp<L: Lane>(x: L) -> L {
    let c = L::splat;
    let x = x.clamp(c(-88.0), c(88.8));
    let n = (x * c(std::f32::consts::LOG2_E)).round();
    // ln 2 = 0.693359375 − 2.12194440e-4, the first part exact in few bits.
    let r = n.mul_add(c(2.12194440e-4), n.neg_mul_add(c(0.693359375), x));
    let p = c(1.9875691500e-4)
        .mul_add(r, c(1.3981999507e-3))
        .mul_add(r, c(8.3334519073e-3))
        .mul_add(r, c(4.1665795894e-2))
        .mul_add(r, c(1.6666665459e-1))
        .mul_add(r, c(5.0000001201e-1));
    let y = p.mul_add(r * r, r + c(1.0));
    y * L::pow2i(n)
}

/// The angle of the point (x, y), in (−π, π]; `y = −0` counts as positive.
#[inline(always)]
pub fn atan2<L: Lane>(y: L, x: L) -> L {
    let c = L::splat;
    let zero = c(0.0);
    let (ax, ay) = (x.abs(), y.abs());
    let (lo, hi) = (ax.min(ay), ax.max(ay));
    let t = L::select(zero.lt(hi), lo / hi, zero);
    // atan t = π/4 + atan((t − 1)/(t + 1)) above tan(π/8), so the polynomial sees |t| ≤ 0.4142.
    let reduce = c(0.414_213_57).lt(t);
    let t = L::select(reduce, (t - c(1.0)) / (t + c(1.0)), t);
    let z = t * t;
    let p = c(8.05374449538e-2)
        .mul_add(z, c(-1.38776856032e-1))
        .mul_add(z, c(1.99777106478e-1))
        .mul_add(z, c(-3.33329491539e-1));
    let a = (p * z).mul_add(t, t) + L::select(reduce, c(std::f32::consts::FRAC_PI_4), zero);
    let a = L::select(ax.lt(ay), c(std::f32::consts::FRAC_PI_2) - a, a);
    let a = L::select(x.lt(zero), c(std::f32::consts::PI) - a, a);
    L::select(y.lt(zero), -a, a)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The approximations at `f32` lanes against std.
    #[test]
    fn sin_cos_matches_std() {
        let mut worst: Real = 0.0;
        for i in -20_000..=20_000 {
            let x = i as Real * 1e-3;
            let (s, c) = sin_cos(x);
            worst = worst.max((s - x.sin()).abs()).max((c - x.cos()).abs());
        }
        assert!(worst <= 6e-8, "worst sin/cos error {worst:e}");
    }

    #[test]
    fn exp_matches_std() {
        let mut worst: Real = 0.0;
        for i in -87_000..=88_000 {
            let x = i as Real * 1e-3;
            worst = worst.max((exp(x) - x.exp()).abs() / x.exp());
        }
        assert!(worst <= 1.2e-7, "worst exp relative error {worst:e}");
        assert_eq!(exp(-200.0), 0.0);
        assert_eq!(exp(100.0), Real::INFINITY);
    }

    #[test]
    fn atan2_matches_std() {
        let mut worst: Real = 0.0;
        for i in -200..=200 {
            for j in -200..=200 {
                let (y, x) = (i as Real * 0.013, j as Real * 0.011);
                worst = worst.max((atan2(y, x) - y.atan2(x)).abs());
            }
        }
        assert!(worst <= 4.8e-7, "worst atan2 error {worst:e}");
        assert_eq!(atan2(0.0, 0.0), 0.0);
    }
}

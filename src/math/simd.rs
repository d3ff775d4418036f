//! What the SIMD lane types share: the register newtype, its arithmetic operators and the
//! [`Lane`](super::Lane) methods that are one intrinsic each, whose names alone differ between
//! instruction sets. Each instruction set's file invokes [`simd_lane!`] with its intrinsics and
//! adds the methods that differ in shape (masks, rounding, comparisons, selection).
//!
//! Every generated method wraps `std::arch` intrinsics: sound only where the processor has the
//! instruction set, and fast only where inlined into a function compiled with it. So the lane
//! types are private to `math`: outside it, code runs on them only through their instruction
//! set's token (`avx2::Avx2`, `avx512::Avx512`), which only detection makes, and whose `run`
//! calls the work inside a `#[target_feature]` function.

/// Defines a lane type over a SIMD register (see the module docs).
macro_rules! simd_lane {
    (
        $(#[$doc:meta])*
        $vis:vis $ty:ident($reg:ty), $width:literal lanes, mask $mask:ty;
        add $add:ident, sub $sub:ident, mul $mul:ident, div $div:ident, set1 $set1:ident, loadu $loadu:ident,
        storeu $storeu:ident, fmadd $fmadd:ident, fnmadd $fnmadd:ident, sqrt $sqrt:ident, min $min:ident,
        max $max:ident;
        $($methods:tt)*
    ) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug)]
        #[repr(transparent)]
        $vis struct $ty($reg);

        simd_lane!(@binary $ty, Add, add, $add);
        simd_lane!(@binary $ty, Sub, sub, $sub);
        simd_lane!(@binary $ty, Mul, mul, $mul);
        simd_lane!(@binary $ty, Div, div, $div);

        impl Lane for $ty {
            const WIDTH: usize = $width;
            type Mask = $mask;
            type Vec3 = V3<Self>;
            type Quat = Q4<Self>;
            type Iso = Frame<Self>;

            #[inline(always)]
            fn splat(x: Real) -> Self {
                // SAFETY (every intrinsic of this type): see the module docs.
                $ty(unsafe { $set1(x) })
            }
            #[inline(always)]
            fn load(src: &[Real]) -> Self {
                assert!(src.len() >= $width);
                $ty(unsafe { $loadu(src.as_ptr()) })
            }
            #[inline(always)]
            fn store(self, dst: &mut [Real]) {
                assert!(dst.len() >= $width);
                unsafe { $storeu(dst.as_mut_ptr(), self.0) }
            }
            #[inline(always)]
            fn mul_add(self, a: Self, b: Self) -> Self {
                $ty(unsafe { $fmadd(self.0, a.0, b.0) })
            }
            #[inline(always)]
            fn neg_mul_add(self, a: Self, b: Self) -> Self {
                $ty(unsafe { $fnmadd(self.0, a.0, b.0) })
            }
            #[inline(always)]
            fn sqrt(self) -> Self {
                $ty(unsafe { $sqrt(self.0) })
            }
            #[inline(always)]
            fn min(self, o: Self) -> Self {
                $ty(unsafe { $min(self.0, o.0) })
            }
            #[inline(always)]
            fn max(self, o: Self) -> Self {
                $ty(unsafe { $max(self.0, o.0) })
            }
            $($methods)*
        }
    };
    (@binary $ty:ident, $tr:ident, $f:ident, $op:ident) => {
        impl std::ops::$tr for $ty {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                $ty(unsafe { $op(self.0, o.0) })
            }
        }
    };
}

pub(crate) use simd_lane;

/// Defines an instruction set's token (see the module docs): made only by `detect`, where
/// `host::Features` has `$feature`, and running work on `$lane` inside a function compiled with
/// `$enable`.
macro_rules! lane_token {
    ($(#[$doc:meta])* $token:ident runs $lane:ident with $enable:literal where $feature:ident) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug)]
        pub struct $token(());

        impl $token {
            /// Environments per register.
            pub const WIDTH: usize = <$lane as Lane>::WIDTH;

            /// The token, where the processor has the instructions.
            pub fn detect() -> Option<$token> {
                crate::host::Features::here().$feature.then_some($token(()))
            }

            /// Runs `op` on these lanes, compiled with the instructions.
            ///
            /// # Safety
            /// `op`'s own contract (the token vouches for the instructions).
            #[inline]
            pub unsafe fn run<O: OnLanes>(self, op: &O, e0: usize) {
                #[target_feature(enable = $enable)]
                unsafe fn on<O: OnLanes>(op: &O, e0: usize) {
                    // SAFETY: forwarded from the caller.
                    unsafe { op.on::<$lane>(e0) }
                }
                // SAFETY: the token exists only where the processor has the instructions; the
                // rest is the caller's.
                unsafe { on(op, e0) }
            }
        }
    };
}

pub(crate) use lane_token;

#[cfg(test)]
mod tests {
    use crate::math::avx2::F32x8;
    use crate::math::avx512::F32x16;
    use crate::math::lane::MAX_LANES;
    use crate::math::{approx, Lane, Real};

    /// Inputs with signs, zeros, ties for rounding, and angles of a few turns.
    const X: [Real; 16] =
        [0.0, -0.0, 0.5, -0.5, 1.5, 2.5, -2.5, 3.7, -7.25, 12.0, 0.125, -1e-3, 6.3, -20.0, 1e-6, 42.0];
    const Y: [Real; 16] = [1.0, 2.0, -0.5, 0.25, -1.5, 2.5, 3.0, -3.7, 7.25, 0.5, -8.0, 1e-3, -6.3, 19.0, 2.0, -1.0];

    fn lanes<L: Lane>(x: L) -> Vec<Real> {
        let mut a = [0.0; MAX_LANES];
        x.store(&mut a);
        a[..L::WIDTH].to_vec()
    }

    /// Every lane operation of `L` against `f32` on the same inputs: exact for the IEEE operations,
    /// within 1e-6 (relative) for the approximations, which fuse their multiply-adds here.
    fn check<L: Lane>() {
        let w = L::WIDTH;
        let (x, y) = (L::load(&X), L::load(&Y));
        let each = |f: &dyn Fn(Real, Real) -> Real| (0..w).map(|i| f(X[i], Y[i])).collect::<Vec<_>>();
        let bits = |v: Vec<Real>| v.into_iter().map(Real::to_bits).collect::<Vec<_>>();
        let same = |got: L, want: Vec<Real>, what: &str| assert_eq!(bits(lanes(got)), bits(want), "{what}");
        same(x + y, each(&|a, b| a + b), "add");
        same(x - y, each(&|a, b| a - b), "sub");
        same(x * y, each(&|a, b| a * b), "mul");
        same(x / y, each(&|a, b| a / b), "div");
        same(-x, each(&|a, _| -a), "neg");
        same(x.mul_add(y, y), each(&|a, b| a.mul_add(b, b)), "mul_add");
        same(x.neg_mul_add(y, y), each(&|a, b| (-a).mul_add(b, b)), "neg_mul_add");
        same(x.abs().sqrt(), each(&|a, _| a.abs().sqrt()), "abs, sqrt");
        same(x.floor(), each(&|a, _| a.floor()), "floor");
        same(x.round(), each(&|a, _| a.round_ties_even()), "round");
        same(x.min(y), each(&|a, b| a.min(b)), "min");
        same(x.max(y), each(&|a, b| a.max(b)), "max");
        same(x.clamp(L::splat(-1.0), L::splat(2.0)), each(&|a, _| a.clamp(-1.0, 2.0)), "clamp");
        same(L::select(x.lt(y), x, y), each(&|a, b| if a < b { a } else { b }), "lt, select");
        same(
            L::select(x.le(y) & !y.le(L::splat(0.0)), x, y),
            each(&|a, b| if a <= b && b > 0.0 { a } else { b }),
            "le, and, not",
        );
        let flags: Vec<bool> = (0..MAX_LANES).map(|i| i % 3 == 0).collect();
        let want = (0..w).map(|i| if flags[i] && X[i] < 0.0 { X[i] } else { Y[i] }).collect();
        same(L::select(L::mask_from(&flags) & x.lt(L::splat(0.0)), x, y), want, "mask_from");
        let n = L::load(&[-127.0, -126.0, -1.0, 0.0, 1.0, 5.0, 127.0, 128.0, -3.0, 2.0, 3.0, 4.0, 6.0, 7.0, 8.0, 9.0]);
        same(L::pow2i(n), lanes(n).into_iter().map(Real::pow2i).collect(), "pow2i");
        let close = |got: L, want: Vec<Real>, what: &str| {
            for (g, w) in lanes(got).into_iter().zip(want) {
                assert!((g - w).abs() <= 1e-6 * w.abs().max(1.0), "{what}: {g} vs {w}");
            }
        };
        let (s, c) = x.sin_cos();
        close(s, each(&|a, _| approx::sin_cos(a).0), "sin");
        close(c, each(&|a, _| approx::sin_cos(a).1), "cos");
        close((-x.abs()).exp(), each(&|a, _| approx::exp(-a.abs())), "exp");
        close(y.atan2(x), each(&|a, b| approx::atan2(b, a)), "atan2");
    }

    #[test]
    fn avx2_lanes_match_f32() {
        if !crate::host::ran_on(crate::host::Features::here().avx2_fma, "AVX2 + FMA lanes against f32") {
            return;
        }
        check::<F32x8>();
    }

    #[test]
    fn avx512_lanes_match_f32() {
        if !crate::host::ran_on(crate::host::Features::here().avx512f, "AVX-512F lanes against f32") {
            return;
        }
        check::<F32x16>();
    }
}

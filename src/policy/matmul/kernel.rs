//! Which matrix kernel runs, and the one entry point every product of the networks goes
//! through: `C = alpha·A·B + beta·C` over strided `f32` views. In bf16 precision the operands
//! are rounded to bf16 and multiplied with fp32 accumulation on the processor's matrix units
//! (AMX tiles, else AVX-512 BF16), or, on a processor with neither, rounded in software and
//! multiplied by the fp32 SGEMM: bf16 means bf16 operands on every processor, so a bf16 run
//! resumes in bf16 wherever it is continued. Master weights, Adam and every elementwise pass stay
//! fp32.

use std::cell::RefCell;

use serde::{Deserialize, Serialize};

use super::fp32::gemm_f32;
use super::view::View;

/// Operand precision of the networks' matrix products.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Precision {
    /// fp32 operands and accumulation: the reference.
    Fp32,
    /// bf16 operands, fp32 accumulation (mixed precision).
    Bf16,
}

impl Precision {
    /// bf16 where the processor has AMX tiles, else fp32: the AVX-512 BF16 kernel computes in
    /// bf16 but is no faster than the fp32 SGEMM at the networks' sizes (`cargo bench --bench
    /// matmul`: 0.7× on these machines), so it runs only when bf16 is asked for.
    pub fn fastest() -> Self {
        if Kernel::Amx.available() {
            Precision::Bf16
        } else {
            Precision::Fp32
        }
    }

    /// The kernel this precision runs on here: bf16 runs in software where no unit has it.
    pub fn kernel(self) -> Kernel {
        match self {
            Precision::Fp32 => Kernel::Fp32,
            Precision::Bf16 if Kernel::Amx.available() => Kernel::Amx,
            Precision::Bf16 if Kernel::Avx512Bf16.available() => Kernel::Avx512Bf16,
            Precision::Bf16 => Kernel::Bf16Software,
        }
    }

    /// `fp32` or `bf16`.
    pub fn name(self) -> &'static str {
        match self {
            Precision::Fp32 => "fp32",
            Precision::Bf16 => "bf16",
        }
    }
}

/// A matrix kernel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Kernel {
    /// fp32 SGEMM (the `gemm` crate's AVX-512, AVX2/FMA or NEON kernels).
    Fp32,
    /// bf16 dot products on AVX-512 BF16.
    Avx512Bf16,
    /// bf16 tile products on Intel AMX.
    Amx,
    /// bf16 operands rounded in software (ties to even, as the packers of the hardware kernels
    /// round), multiplied by the fp32 SGEMM: the same products as the bf16 units, slower; runs on
    /// every processor.
    Bf16Software,
}

impl Kernel {
    /// The precision it computes in.
    pub fn precision(self) -> Precision {
        match self {
            Kernel::Fp32 => Precision::Fp32,
            Kernel::Avx512Bf16 | Kernel::Amx | Kernel::Bf16Software => Precision::Bf16,
        }
    }

    /// A short description for logs and benchmarks.
    pub fn name(self) -> &'static str {
        match self {
            Kernel::Fp32 => "fp32 SGEMM",
            Kernel::Avx512Bf16 => "bf16 on AVX-512 BF16",
            Kernel::Amx => "bf16 on AMX tiles",
            Kernel::Bf16Software => "bf16 rounded in software, fp32 SGEMM",
        }
    }

    /// The instructions its products run on here: the fp32 SGEMM takes the widest of AVX-512
    /// and AVX2/FMA the processor has (the `gemm` crate's own choice, on the same detection).
    pub fn instructions(self) -> &'static str {
        let f = crate::host::Features::here();
        match self {
            Kernel::Amx => "AMX-BF16 tiles",
            Kernel::Avx512Bf16 => "AVX-512 BF16",
            Kernel::Fp32 | Kernel::Bf16Software if f.avx512f => "AVX-512",
            Kernel::Fp32 | Kernel::Bf16Software if f.avx2_fma => "AVX2+FMA",
            Kernel::Fp32 | Kernel::Bf16Software => "portable",
        }
    }

    /// Whether it can run on this processor (`host::HIDE_AMX_VAR` hides the AMX tiles).
    pub fn available(self) -> bool {
        match self {
            Kernel::Fp32 | Kernel::Bf16Software => true,
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512Bf16 => super::pack::bf16_packers_available(),
            #[cfg(target_arch = "x86_64")]
            Kernel::Amx => super::amx::available(),
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }
}

/// Per-thread packed operands and the padded product, reused from call to call.
#[derive(Default)]
struct Scratch {
    a: Vec<u16>,
    b: Vec<u16>,
    c: Vec<f32>,
    /// The software kernel's rounded operands, row-major.
    rounded_a: Vec<f32>,
    rounded_b: Vec<f32>,
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::default());
}

/// `c (row-major a.rows × b.cols) = alpha · a · b + beta · c` on `kernel` (`c` is not read when
/// `beta` is 0). A bf16 unit the processor lacks is replaced by the software bf16 kernel, so the
/// operands are bf16 whenever the kernel's precision is.
pub fn gemm(kernel: Kernel, alpha: f32, a: View, b: View, beta: f32, c: &mut [f32]) {
    assert_eq!(a.cols, b.rows, "inner dimensions");
    assert!(a.span() <= a.data.len() && b.span() <= b.data.len(), "view out of bounds");
    assert!(c.len() >= a.rows * b.cols, "output too small");
    if kernel == Kernel::Fp32 || a.rows == 0 || b.cols == 0 {
        return gemm_f32(alpha, a, b, beta, c);
    }
    if kernel == Kernel::Bf16Software || !kernel.available() {
        return SCRATCH.with_borrow_mut(|s| {
            round_to_bf16(&a, &mut s.rounded_a);
            round_to_bf16(&b, &mut s.rounded_b);
            let (ra, rb) = (View::rows(&s.rounded_a, a.rows, a.cols), View::rows(&s.rounded_b, b.rows, b.cols));
            gemm_f32(alpha, ra, rb, beta, c)
        });
    }
    #[cfg(target_arch = "x86_64")]
    SCRATCH.with_borrow_mut(|s| {
        let (m, n) = (a.rows, b.cols);
        // Whole 32 × 32 blocks with alpha 1 and beta 0 or 1 go straight into `c`; anything
        // else through the padded scratch product.
        let direct = m % 32 == 0 && n % 32 == 0 && alpha == 1.0 && (beta == 0.0 || beta == 1.0);
        // SAFETY: the kernel is available (checked above), which includes AVX-512 F, BW and
        // BF16; the packers size their outputs, the products get the padded sizes, and `c`
        // holds m rows of n (asserted above) where the product is written directly.
        unsafe {
            let (mp, kp) = super::pack::pack_a(&a, &mut s.a);
            let (_, np) = super::pack::pack_b(&b, &mut s.b);
            let (out, ldc, accumulate) = if direct {
                (c.as_mut_ptr(), n, beta == 1.0)
            } else {
                s.c.resize(mp * np, 0.0);
                (s.c.as_mut_ptr(), np, false)
            };
            match kernel {
                Kernel::Amx => super::amx::multiply(&s.a, &s.b, out, ldc, accumulate, mp, np, kp),
                _ => super::avx512_bf16::multiply(&s.a, &s.b, out, ldc, accumulate, mp, np, kp),
            }
            if !direct {
                scale_into(&s.c, np, alpha, beta, &mut c[..m * n], n);
            }
        }
    });
}

/// `out` = the view's elements rounded to the nearest bf16 (ties to even), row-major.
fn round_to_bf16(v: &View, out: &mut Vec<f32>) {
    out.clear();
    out.extend((0..v.rows).flat_map(|r| (0..v.cols).map(move |c| (r, c))).map(|(r, c)| round_bf16(v.at(r, c))));
}

/// The bf16 value nearest `x` (ties to even; NaN stays NaN), as an `f32`.
#[inline]
pub(super) fn round_bf16(x: f32) -> f32 {
    let b = x.to_bits();
    if x.is_nan() {
        return f32::from_bits((b | 0x0040_0000) & 0xffff_0000);
    }
    f32::from_bits(b.wrapping_add(0x7fff + ((b >> 16) & 1)) & 0xffff_0000)
}

/// `c = alpha · p + beta · c` row by row, `p` with row stride `ldp` (`c` not read when beta is 0).
///
/// # Safety
/// The processor must support AVX-512 F.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn scale_into(p: &[f32], ldp: usize, alpha: f32, beta: f32, c: &mut [f32], n: usize) {
    for (row, prod) in c.chunks_exact_mut(n).zip(p.chunks_exact(ldp)) {
        if beta == 0.0 {
            row.iter_mut().zip(prod).for_each(|(y, p)| *y = alpha * p);
        } else {
            row.iter_mut().zip(prod).for_each(|(y, p)| *y = alpha * p + beta * *y);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::pack::{bf16_bits, bf16_value};
    use super::*;

    fn matrix(rows: usize, cols: usize, seed: u64) -> Vec<f32> {
        let mut x = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
        (0..rows * cols)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                (x >> 40) as f32 / (1u64 << 23) as f32 - 1.0
            })
            .collect()
    }

    /// Every available kernel, on row-major and transposed operands of padded and unpadded
    /// sizes, against the f64 product of the bf16-rounded operands (bf16 products are exact in
    /// fp32, so only the fp32 accumulation differs), with alpha and beta applied.
    #[test]
    fn kernels_match_the_product_of_rounded_operands() {
        let round = |v: f32| bf16_value(bf16_bits(v));
        for kernel in [Kernel::Fp32, Kernel::Bf16Software, Kernel::Avx512Bf16, Kernel::Amx] {
            if !crate::host::ran_on(kernel.available(), &format!("matmul kernel {}", kernel.name())) {
                continue;
            }
            for (m, k, n) in [(1, 1, 1), (5, 7, 3), (32, 32, 32), (100, 25, 128), (256, 128, 7), (128, 256, 128)] {
                let (ad, bd, c0) = (matrix(m, k, 1), matrix(k, n, 2), matrix(m, n, 3));
                for transposed in [false, true] {
                    let ta: Vec<f32>;
                    let a = if transposed {
                        ta = (0..k * m).map(|i| ad[(i % m) * k + i / m]).collect();
                        View::rows(&ta, k, m).t()
                    } else {
                        View::rows(&ad, m, k)
                    };
                    let b = View::rows(&bd, k, n);
                    let mut c = c0.clone();
                    gemm(kernel, 0.5, a, b, 2.0, &mut c);
                    let q = |v: f32| if kernel == Kernel::Fp32 { v } else { round(v) };
                    for r in 0..m {
                        for j in 0..n {
                            let dot: f64 = (0..k).map(|i| q(a.at(r, i)) as f64 * q(b.at(i, j)) as f64).sum();
                            let want = 0.5 * dot + 2.0 * c0[r * n + j] as f64;
                            let tol = 1e-5 * (k as f64).sqrt() * (1.0 + want.abs());
                            let got = c[r * n + j] as f64;
                            assert!(
                                (got - want).abs() < tol,
                                "{} {m}×{k}×{n} t={transposed} ({r},{j}): {got} vs {want}",
                                kernel.name()
                            );
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn beta_zero_does_not_read_the_output() {
        let (a, b) = (matrix(40, 40, 4), matrix(40, 40, 5));
        let runs = |k: &Kernel| crate::host::ran_on(k.available(), &format!("beta-0 product on {}", k.name()));
        for kernel in [Kernel::Fp32, Kernel::Bf16Software, Kernel::Avx512Bf16, Kernel::Amx].into_iter().filter(runs) {
            let mut c = vec![f32::NAN; 1600];
            gemm(kernel, 1.0, View::rows(&a, 40, 40), View::rows(&b, 40, 40), 0.0, &mut c);
            assert!(c.iter().all(|v| v.is_finite()), "{}", kernel.name());
        }
    }

    #[test]
    fn precision_resolves_to_an_available_kernel() {
        assert_eq!(Precision::Fp32.kernel(), Kernel::Fp32);
        let k = Precision::Bf16.kernel();
        assert!(k.available());
        assert_eq!(k.precision(), Precision::Bf16, "bf16 is bf16 on every processor");
        assert_eq!(Precision::fastest() == Precision::Bf16, k == Kernel::Amx);
        crate::host::ran_on(true, &format!("bf16 precision runs as {}", k.name()));
    }

    /// The software rounding is the packers' rounding, on ordinary values, ties, overflow to
    /// infinity and NaN.
    #[test]
    fn software_rounding_matches_the_reference_conversion() {
        let mut values = matrix(1, 4000, 9);
        values.extend([0.0, -0.0, 1.0 + 2f32.powi(-8), 1.0 + 3.0 * 2f32.powi(-8), f32::MAX, f32::INFINITY, f32::NAN]);
        for v in values {
            let (want, got) = (bf16_value(bf16_bits(v)), round_bf16(v));
            assert!(want.to_bits() == got.to_bits() || (want.is_nan() && got.is_nan()), "{v}: {got} vs {want}");
        }
        assert_eq!(round_bf16(1.0 + 2f32.powi(-8)), 1.0, "a tie rounds to the even neighbour");
    }
}

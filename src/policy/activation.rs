//! The MLP's elementwise passes — bias + tanh forward, the bias-gradient sums, and the tanh
//! gradient fused with the sums of the layer below —
//! compiled for AVX-512 and for AVX2+FMA and dispatched at run time (the portable build targets
//! baseline x86-64, whose SSE2 vectors are a quarter of AVX-512's width). The same scalar code
//! is vectorised each time, with no reassociation, so every path gives the same bits.

/// Inputs beyond ±`TANH_CLAMP` give tanh(±`TANH_CLAMP`) (1 − 3e-8 in exact arithmetic).
pub const TANH_CLAMP: f32 = 9.0;

/// The numerator of the rational tanh as a polynomial in x² (times x), highest degree first.
#[allow(clippy::excessive_precision)]
pub const TANH_NUMERATOR: [f32; 7] =
    [-2.760_768_5e-16, 2.000_188e-13, -8.604_672e-11, 5.122_297e-8, 1.485_722_4e-5, 6.372_619_3e-4, 4.893_524_6e-3];

/// The denominator of the rational tanh as a polynomial in x², highest degree first.
#[allow(clippy::excessive_precision)]
pub const TANH_DENOMINATOR: [f32; 4] = [1.198_258_4e-6, 1.185_347_1e-4, 2.268_434_6e-3, 4.893_525e-3];

/// tanh as Eigen's rational approximation (odd degree-13 over even degree-6 polynomial, input
/// clamped to ±[`TANH_CLAMP`]): within 4e-7 of the exact value and branch-free, so it
/// vectorises. The standard library's `tanh` is a scalar libm call. The policy kernel
/// (`shaders/policy.wgsl`) evaluates the same coefficients in the same order.
#[inline(always)]
pub fn tanh(x: f32) -> f32 {
    let x = x.clamp(-TANH_CLAMP, TANH_CLAMP);
    let x2 = x * x;
    let horner = |c: &[f32]| c[1..].iter().fold(c[0], |acc, &k| acc * x2 + k);
    x * horner(&TANH_NUMERATOR) / horner(&TANH_DENOMINATOR)
}

#[inline(always)]
fn bias_tanh_portable(out: &mut [f32], bias: &[f32], activate: bool) {
    for row in out.chunks_exact_mut(bias.len()) {
        for (x, b) in row.iter_mut().zip(bias) {
            let v = *x + b;
            *x = if activate { tanh(v) } else { v };
        }
    }
}

#[inline(always)]
fn column_sums_portable(sums: &mut [f32], rows: &[f32]) {
    for row in rows.chunks_exact(sums.len()) {
        for (s, v) in sums.iter_mut().zip(row) {
            *s += v;
        }
    }
}

#[inline(always)]
fn tanh_grad_sums_portable(d: &mut [f32], a: &[f32], sums: &mut [f32]) {
    for (row, act) in d.chunks_exact_mut(sums.len()).zip(a.chunks_exact(sums.len())) {
        for ((d, a), s) in row.iter_mut().zip(act).zip(sums.iter_mut()) {
            *d *= 1.0 - a * a;
            *s += *d;
        }
    }
}

/// The portable passes compiled for one instruction set.
#[cfg(target_arch = "x86_64")]
macro_rules! compiled_for {
    ($name:ident, $features:literal) => {
        mod $name {
            #[target_feature(enable = $features)]
            pub unsafe fn bias_tanh(out: &mut [f32], bias: &[f32], activate: bool) {
                super::bias_tanh_portable(out, bias, activate)
            }

            #[target_feature(enable = $features)]
            pub unsafe fn column_sums(sums: &mut [f32], rows: &[f32]) {
                super::column_sums_portable(sums, rows)
            }

            #[target_feature(enable = $features)]
            pub unsafe fn tanh_grad_sums(d: &mut [f32], a: &[f32], sums: &mut [f32]) {
                super::tanh_grad_sums_portable(d, a, sums)
            }
        }
    };
}

#[cfg(target_arch = "x86_64")]
compiled_for!(avx512, "avx512f,avx512vl,avx2,fma");
#[cfg(target_arch = "x86_64")]
compiled_for!(avx2, "avx2,fma");

/// The widest instruction set the passes are compiled for that this processor has.
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy, PartialEq)]
enum Width {
    Avx512,
    Avx2,
    Portable,
}

#[cfg(target_arch = "x86_64")]
fn width() -> Width {
    static W: std::sync::OnceLock<Width> = std::sync::OnceLock::new();
    *W.get_or_init(|| {
        let f = crate::host::Features::here();
        if f.avx512f && f.avx512vl && f.avx2_fma {
            Width::Avx512
        } else if f.avx2_fma {
            Width::Avx2
        } else {
            Width::Portable
        }
    })
}

/// The instruction set the passes run on here: `AVX-512`, `AVX2+FMA` or `portable`.
pub fn instructions() -> &'static str {
    #[cfg(target_arch = "x86_64")]
    match width() {
        Width::Avx512 => return "AVX-512",
        Width::Avx2 => return "AVX2+FMA",
        Width::Portable => {}
    }
    "portable"
}

/// Runs `$pass` of the widest compiled module this processor supports.
macro_rules! dispatch {
    ($pass:ident, $portable:ident ($($arg:expr),*)) => {{
        #[cfg(target_arch = "x86_64")]
        // SAFETY: each module runs only where the processor has its features.
        match width() {
            Width::Avx512 => return unsafe { avx512::$pass($($arg),*) },
            Width::Avx2 => return unsafe { avx2::$pass($($arg),*) },
            Width::Portable => {}
        }
        $portable($($arg),*)
    }};
}

/// Adds `bias` to every row of `out` `(rows, bias.len())`, then applies tanh if `activate`.
pub fn bias_activation(out: &mut [f32], bias: &[f32], activate: bool) {
    dispatch!(bias_tanh, bias_tanh_portable(out, bias, activate))
}

/// Adds the column sums of `rows` `(n, sums.len())` into `sums` (the bias gradient).
pub fn add_column_sums(sums: &mut [f32], rows: &[f32]) {
    dispatch!(column_sums, column_sums_portable(sums, rows))
}

/// `d ← d ⊙ (1 − a²)`, the gradient through tanh given its output `a` `(n, sums.len())`, and
/// the column sums of the result added into `sums` (the bias gradient of the layer below), in
/// one pass.
pub fn tanh_backward(d: &mut [f32], a: &[f32], sums: &mut [f32]) {
    dispatch!(tanh_grad_sums, tanh_grad_sums_portable(d, a, sums))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rational_tanh_is_accurate() {
        let xs: Vec<f32> = (-2000..=2000).map(|i| i as f32 * 0.005).collect();
        let mut v = xs.clone();
        bias_activation(&mut v, &[0.0], true);
        let worst = xs.iter().zip(&v).map(|(x, t)| (*t as f64 - (*x as f64).tanh()).abs()).fold(0.0, f64::max);
        assert!(worst < 1e-6, "max error {worst}");
        assert_eq!(tanh(50.0), tanh(9.0));
        let (mut d, mut s) = (vec![2.0; 6], vec![1.0; 3]);
        tanh_backward(&mut d, &[0.0, 0.5, -1.0, 0.5, 0.0, 0.0], &mut s);
        assert_eq!(d, [2.0, 1.5, 0.0, 1.5, 2.0, 2.0]);
        assert_eq!(s, [4.5, 4.5, 3.0]);
        let mut rows = vec![1.0, 2.0, 3.0, 4.0];
        bias_activation(&mut rows, &[10.0, 20.0], false);
        assert_eq!(rows, [11.0, 22.0, 13.0, 24.0]);
        let mut sums = vec![1.0, 1.0];
        add_column_sums(&mut sums, &rows);
        assert_eq!(sums, [25.0, 47.0]);
    }

    /// The module doc's promise: every compiled width gives the portable code's bits.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn every_width_gives_the_same_bits() {
        let xs: Vec<f32> = (0..1000).map(|i| ((i * 7919) % 2000) as f32 / 100.0 - 10.0).collect();
        let bias: Vec<f32> = (0..10).map(|i| i as f32 * 0.1 - 0.5).collect();
        let mut want = xs.clone();
        bias_tanh_portable(&mut want, &bias, true);
        let (mut g_want, mut gs_want) = (xs.clone(), vec![0.25; 10]);
        tanh_grad_sums_portable(&mut g_want, &want, &mut gs_want);
        let mut s_want = vec![0.5; 10];
        column_sums_portable(&mut s_want, &xs);
        type Kernels = (
            unsafe fn(&mut [f32], &[f32], bool),
            unsafe fn(&mut [f32], &[f32], &mut [f32]),
            unsafe fn(&mut [f32], &[f32]),
        );
        let widths: [(bool, &str, Kernels); 2] = [
            (width() == Width::Avx512, "AVX-512", (avx512::bias_tanh, avx512::tanh_grad_sums, avx512::column_sums)),
            (width() != Width::Portable, "AVX2+FMA", (avx2::bias_tanh, avx2::tanh_grad_sums, avx2::column_sums)),
        ];
        let runs = |w: &(bool, &str, Kernels)| {
            crate::host::ran_on(w.0, &format!("{} elementwise passes against portable", w.1))
        };
        for (_, _, (bias_tanh, tanh_grad, column_sums)) in widths.into_iter().filter(runs) {
            let mut got = xs.clone();
            let (mut g, mut gs) = (xs.clone(), vec![0.25; 10]);
            let mut sums = vec![0.5; 10];
            // SAFETY: only the widths this processor has run.
            unsafe {
                bias_tanh(&mut got, &bias, true);
                tanh_grad(&mut g, &got, &mut gs);
                column_sums(&mut sums, &xs);
            }
            assert_eq!(got, want);
            assert_eq!(g, g_want);
            assert_eq!(gs, gs_want);
            assert_eq!(sums, s_want);
        }
    }
}

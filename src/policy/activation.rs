//! The MLP's elementwise passes — bias + tanh forward, tanh gradient and bias-gradient sums —
//! dispatched at run time to AVX2+FMA code where the processor has it (the portable build
//! targets baseline x86-64, whose SSE2 vectors are half the width and have no FMA).

/// tanh as Eigen's rational approximation (odd degree-13 over even degree-6 polynomial, input
/// clamped to ±9): within 2e-7 of the exact value and branch-free, so it vectorises. The
/// standard library's `tanh` is a scalar libm call.
#[inline(always)]
#[allow(clippy::excessive_precision)]
pub fn tanh(x: f32) -> f32 {
    let x = x.clamp(-9.0, 9.0);
    let x2 = x * x;
    let mut p = -2.760_768_5e-16_f32;
    p = p * x2 + 2.000_188e-13;
    p = p * x2 + -8.604_672e-11;
    p = p * x2 + 5.122_297e-8;
    p = p * x2 + 1.485_722_4e-5;
    p = p * x2 + 6.372_619_3e-4;
    p = p * x2 + 4.893_524_6e-3;
    let mut q = 1.198_258_4e-6_f32;
    q = q * x2 + 1.185_347_1e-4;
    q = q * x2 + 2.268_434_6e-3;
    q = q * x2 + 4.893_525e-3;
    x * p / q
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
fn tanh_grad_portable(d: &mut [f32], a: &[f32]) {
    d.iter_mut().zip(a).for_each(|(d, a)| *d *= 1.0 - a * a);
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    #[target_feature(enable = "avx2,fma")]
    pub unsafe fn bias_tanh(out: &mut [f32], bias: &[f32], activate: bool) {
        super::bias_tanh_portable(out, bias, activate)
    }

    #[target_feature(enable = "avx2,fma")]
    pub unsafe fn column_sums(sums: &mut [f32], rows: &[f32]) {
        super::column_sums_portable(sums, rows)
    }

    #[target_feature(enable = "avx2,fma")]
    pub unsafe fn tanh_grad(d: &mut [f32], a: &[f32]) {
        super::tanh_grad_portable(d, a)
    }

    pub fn has_avx2() -> bool {
        static HAS: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
        *HAS.get_or_init(|| is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma"))
    }
}

/// Adds `bias` to every row of `out` `(rows, bias.len())`, then applies tanh if `activate`.
pub fn bias_activation(out: &mut [f32], bias: &[f32], activate: bool) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: runs only where the processor supports AVX2 and FMA.
    if x86::has_avx2() {
        return unsafe { x86::bias_tanh(out, bias, activate) };
    }
    bias_tanh_portable(out, bias, activate)
}

/// Adds the column sums of `rows` `(n, sums.len())` into `sums` (the bias gradient).
pub fn add_column_sums(sums: &mut [f32], rows: &[f32]) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: runs only where the processor supports AVX2 and FMA.
    if x86::has_avx2() {
        return unsafe { x86::column_sums(sums, rows) };
    }
    column_sums_portable(sums, rows)
}

/// `d ← d ⊙ (1 − a²)`: the gradient through tanh given its output `a`.
pub fn tanh_backward(d: &mut [f32], a: &[f32]) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: runs only where the processor supports AVX2 and FMA.
    if x86::has_avx2() {
        return unsafe { x86::tanh_grad(d, a) };
    }
    tanh_grad_portable(d, a)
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
        let mut d = vec![2.0; 3];
        tanh_backward(&mut d, &[0.0, 0.5, -1.0]);
        assert_eq!(d, [2.0, 1.5, 0.0]);
        let mut rows = vec![1.0, 2.0, 3.0, 4.0];
        bias_activation(&mut rows, &[10.0, 20.0], false);
        assert_eq!(rows, [11.0, 22.0, 13.0, 24.0]);
        let mut sums = vec![1.0, 1.0];
        add_column_sums(&mut sums, &rows);
        assert_eq!(sums, [25.0, 47.0]);
    }
}

//! A tanh MLP with a linear output layer over a flat parameter slice, batched forward and
//! backward. Weights are `(out, in)` row-major followed by the bias, layer after layer — the
//! layout PyTorch's `nn.Linear` uses, so exported weights read the same.

use super::activation::{add_column_sums, bias_activation, tanh_backward};
use super::matmul::{gemm, Kernel, View};

/// Layer sizes `[in, hidden..., out]` and where each layer's parameters sit.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MlpShape {
    /// Sizes of the input, the hidden layers and the output.
    pub sizes: Vec<usize>,
}

impl MlpShape {
    /// An MLP from `input` through `hidden` to `output`.
    pub fn new(input: usize, hidden: &[usize], output: usize) -> Self {
        let mut sizes = vec![input];
        sizes.extend_from_slice(hidden);
        sizes.push(output);
        MlpShape { sizes }
    }

    /// Number of weight layers.
    pub fn layers(&self) -> usize {
        self.sizes.len() - 1
    }

    /// Output size.
    pub fn output(&self) -> usize {
        *self.sizes.last().expect("an MLP has an output")
    }

    /// Offset of layer `l`'s weights; its bias follows them.
    pub fn offset(&self, l: usize) -> usize {
        (0..l).map(|i| self.sizes[i + 1] * (self.sizes[i] + 1)).sum()
    }

    /// Total parameters.
    pub fn n_params(&self) -> usize {
        self.offset(self.layers())
    }

    /// Floating-point operations of the matrix products for one row of a training pass: the
    /// forward product of every layer, its weight gradient, and its input gradient for every
    /// layer but the first (the input needs none); two per multiply-add.
    pub fn train_flops_per_row(&self) -> u64 {
        let macs: usize =
            (0..self.layers()).map(|l| self.sizes[l] * self.sizes[l + 1] * if l == 0 { 2 } else { 3 }).sum();
        2 * macs as u64
    }
}

/// Activations of one batch, kept for the backward pass.
#[derive(Clone, Debug, Default)]
pub struct MlpCache {
    /// `acts[l]`: output of layer l, `(batch, sizes[l + 1])` row-major (tanh for hidden layers).
    pub acts: Vec<Vec<f32>>,
    /// Rows of the batch.
    pub batch: usize,
    /// Scratch gradients, one per layer output.
    grads: Vec<Vec<f32>>,
}

/// Forward pass of `batch` rows of `x` `(batch, in)` with `kernel`'s products; the output is
/// `cache.acts.last()`.
pub fn forward(kernel: Kernel, shape: &MlpShape, params: &[f32], x: &[f32], batch: usize, cache: &mut MlpCache) {
    let layers = shape.layers();
    cache.batch = batch;
    cache.acts.resize_with(layers, Vec::new);
    for l in 0..layers {
        let (n_in, n_out) = (shape.sizes[l], shape.sizes[l + 1]);
        let off = shape.offset(l);
        let w = View::rows(&params[off..off + n_out * n_in], n_out, n_in);
        let bias = &params[off + n_out * n_in..off + n_out * (n_in + 1)];
        let mut out = std::mem::take(&mut cache.acts[l]);
        out.resize(batch * n_out, 0.0);
        let input = if l == 0 { x } else { &cache.acts[l - 1] };
        gemm(kernel, 1.0, View::rows(&input[..batch * n_in], batch, n_in), w.t(), 0.0, &mut out);
        bias_activation(&mut out, bias, l + 1 < layers);
        cache.acts[l] = out;
    }
}

/// Backward pass with `kernel`'s products: given `d_out = ∂L/∂output` `(batch, out)`, writes
/// `∂L/∂params` into `grads` (every element; nothing is read). Each weight gradient is its
/// product written in place, and each hidden layer's bias gradient is summed in the same pass
/// that takes the gradient through its tanh.
pub fn backward(
    kernel: Kernel,
    shape: &MlpShape,
    params: &[f32],
    x: &[f32],
    cache: &mut MlpCache,
    d_out: &[f32],
    grads: &mut [f32],
) {
    let layers = shape.layers();
    let batch = cache.batch;
    cache.grads.resize_with(layers, Vec::new);
    let mut dz = std::mem::take(&mut cache.grads[layers - 1]);
    dz.clear();
    dz.extend_from_slice(&d_out[..batch * shape.output()]);
    let top_bias = shape.offset(layers) - shape.output()..shape.offset(layers);
    grads[top_bias.clone()].fill(0.0);
    add_column_sums(&mut grads[top_bias], &dz);
    for l in (0..layers).rev() {
        let (n_in, n_out) = (shape.sizes[l], shape.sizes[l + 1]);
        let off = shape.offset(l);
        let input = if l == 0 { &x[..batch * n_in] } else { &cache.acts[l - 1][..] };
        let (below, this) = grads.split_at_mut(off);
        // dW = dZᵀ · A_prev
        gemm(
            kernel,
            1.0,
            View::rows(&dz, batch, n_out).t(),
            View::rows(input, batch, n_in),
            0.0,
            &mut this[..n_out * n_in],
        );
        if l > 0 {
            // dA_prev = dZ · W, then through tanh: dZ_prev = dA_prev ⊙ (1 − A_prev²), its column
            // sums the bias gradient of layer l − 1 (which ends where this layer begins).
            let mut dprev = std::mem::take(&mut cache.grads[l - 1]);
            dprev.resize(batch * n_in, 0.0);
            let w = View::rows(&params[off..off + n_out * n_in], n_out, n_in);
            gemm(kernel, 1.0, View::rows(&dz, batch, n_out), w, 0.0, &mut dprev);
            let bias_below = &mut below[off - n_in..];
            bias_below.fill(0.0);
            tanh_backward(&mut dprev, input, bias_below);
            cache.grads[l] = dz;
            dz = dprev;
        }
    }
    cache.grads[0] = dz;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::KeyedRng;

    /// The Panda actor (25 → 128 → 128 → 128 → 7): forward 3200 + 2·16384 + 896 multiply-adds,
    /// the same again for the weight gradients, and 2·16384 + 896 for the input gradients.
    #[test]
    fn training_flops_of_the_thesis_actor() {
        let fwd = 3200 + 2 * 16384 + 896;
        assert_eq!(MlpShape::new(25, &[128, 128, 128], 7).train_flops_per_row(), 2 * (2 * fwd + 2 * 16384 + 896));
        assert_eq!(MlpShape::new(3, &[], 2).train_flops_per_row(), 2 * 2 * 6, "one layer: no input gradient");
    }

    /// L = Σ c ⊙ f(x): gradients against central differences in f64-accumulated f32.
    #[test]
    fn gradients_match_finite_differences() {
        let shape = MlpShape::new(5, &[8, 6], 3);
        let rng = KeyedRng { seed: 3 };
        let params: Vec<f32> = (0..shape.n_params()).map(|i| 0.5 * rng.normals(i as u32, 0, 0)[0]).collect();
        let batch = 4;
        let x: Vec<f32> = (0..batch * 5).map(|i| rng.normals(i as u32, 1, 0)[0]).collect();
        let c: Vec<f32> = (0..batch * 3).map(|i| rng.normals(i as u32, 2, 0)[0]).collect();
        let loss = |p: &[f32]| {
            let mut cache = MlpCache::default();
            forward(Kernel::Fp32, &shape, p, &x, batch, &mut cache);
            cache.acts.last().unwrap().iter().zip(&c).map(|(a, b)| (*a as f64) * (*b as f64)).sum::<f64>()
        };
        let mut cache = MlpCache::default();
        forward(Kernel::Fp32, &shape, &params, &x, batch, &mut cache);
        let mut grads = vec![0.0; shape.n_params()];
        backward(Kernel::Fp32, &shape, &params, &x, &mut cache, &c, &mut grads);
        let h = 1e-2f32;
        for i in 0..shape.n_params() {
            let mut p = params.clone();
            p[i] += h;
            let up = loss(&p);
            p[i] -= 2.0 * h;
            let down = loss(&p);
            let fd = (up - down) / (2.0 * h as f64);
            assert!((fd - grads[i] as f64).abs() < 2e-3 * (1.0 + fd.abs()), "param {i}: fd {fd} vs {}", grads[i]);
        }
    }

    /// bf16 products change outputs and gradients by the operands' rounding (2⁻⁹ relative),
    /// not more: forward and backward of a 3 × 128 network against fp32.
    #[test]
    fn bf16_agrees_with_fp32_to_its_rounding() {
        let kernel = crate::policy::matmul::Precision::Bf16.kernel();
        crate::host::ran_on(true, &format!("bf16 network test on {}", kernel.name()));
        let shape = MlpShape::new(25, &[128, 128, 128], 7);
        let rng = KeyedRng { seed: 5 };
        let params: Vec<f32> = (0..shape.n_params()).map(|i| 0.1 * rng.normals(i as u32, 0, 0)[0]).collect();
        let batch = 256;
        let x: Vec<f32> = (0..batch * 25).map(|i| rng.normals(i as u32, 1, 0)[0]).collect();
        let c: Vec<f32> = (0..batch * 7).map(|i| rng.normals(i as u32, 2, 0)[0]).collect();
        let run = |k: Kernel| {
            let mut cache = MlpCache::default();
            forward(k, &shape, &params, &x, batch, &mut cache);
            let mut grads = vec![0.0; shape.n_params()];
            backward(k, &shape, &params, &x, &mut cache, &c, &mut grads);
            (cache.acts.last().unwrap().clone(), grads)
        };
        let ((y32, g32), (y16, g16)) = (run(Kernel::Fp32), run(kernel));
        let rel = |a: &[f32], b: &[f32]| {
            let num: f64 = a.iter().zip(b).map(|(x, y)| ((x - y) as f64).powi(2)).sum();
            let den: f64 = a.iter().map(|x| (*x as f64).powi(2)).sum();
            (num / den).sqrt()
        };
        let (ey, eg) = (rel(&y32, &y16), rel(&g32, &g16));
        assert!(ey < 1e-2 && eg < 2e-2, "relative error: outputs {ey}, gradients {eg}");
        assert!(ey > 0.0, "the bf16 kernel rounds its operands");
    }
}

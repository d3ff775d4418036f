//! Orthogonal initialisation (Saxe et al. 2014), as PyTorch's `nn.init.orthogonal_`: QR of a
//! Gaussian matrix, signs fixed by the diagonal of R, scaled by a gain. Biases start at zero.

use crate::rng::KeyedRng;

/// An orthogonal `(rows, cols)` row-major matrix times `gain`, from the keyed stream `stream`.
pub fn orthogonal(rows: usize, cols: usize, gain: f32, rng: &KeyedRng, stream: u32) -> Vec<f32> {
    // Orthonormalise the columns of a tall (big × small) Gaussian matrix; transpose if wide.
    let (big, small) = (rows.max(cols), rows.min(cols));
    let mut q: Vec<Vec<f64>> =
        (0..small).map(|c| (0..big).map(|r| rng.normals(r as u32, c as u32, stream)[0] as f64).collect()).collect();
    for c in 0..small {
        for p in 0..c {
            let d: f64 = q[c].iter().zip(&q[p]).map(|(a, b)| a * b).sum();
            let (head, tail) = q.split_at_mut(c);
            for (x, y) in tail[0].iter_mut().zip(&head[p]) {
                *x -= d * y;
            }
        }
        // Gram–Schmidt's R diagonal is the positive norm, which is the sign-fixed QR.
        let n = q[c].iter().map(|v| v * v).sum::<f64>().sqrt().max(1e-12);
        q[c].iter_mut().for_each(|v| *v /= n);
    }
    let mut out = vec![0.0f32; rows * cols];
    for r in 0..rows {
        for c in 0..cols {
            let v = if rows >= cols { q[c][r] } else { q[r][c] };
            out[r * cols + c] = gain * v as f32;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_or_columns_are_orthonormal() {
        let rng = KeyedRng { seed: 9 };
        for (rows, cols) in [(6, 4), (4, 6), (5, 5)] {
            let w = orthogonal(rows, cols, 2.0, &rng, 0);
            // W Wᵀ = 4 I (wide) or Wᵀ W = 4 I (tall).
            let (n, dot): (usize, Box<dyn Fn(usize, usize) -> f32>) = if rows >= cols {
                (cols, Box::new(|a, b| (0..rows).map(|r| w[r * cols + a] * w[r * cols + b]).sum()))
            } else {
                (rows, Box::new(|a, b| (0..cols).map(|c| w[a * cols + c] * w[b * cols + c]).sum()))
            };
            for a in 0..n {
                for b in 0..n {
                    let want = if a == b { 4.0 } else { 0.0 };
                    assert!((dot(a, b) - want).abs() < 1e-4, "{rows}x{cols} ({a},{b}) = {}", dot(a, b));
                }
            }
        }
    }
}

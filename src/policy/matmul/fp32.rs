//! The fp32 matrix product `C = alpha·A·B + beta·C` over strided views, on the `gemm` crate
//! (which selects AVX-512, AVX2/FMA or NEON kernels at run time): the reference precision.

use super::view::View;

/// `c (row-major a.rows × b.cols) = alpha · a · b + beta · c`.
pub fn gemm_f32(alpha: f32, a: View, b: View, beta: f32, c: &mut [f32]) {
    assert_eq!(a.cols, b.rows, "inner dimensions");
    assert!(a.span() <= a.data.len() && b.span() <= b.data.len(), "view out of bounds");
    assert!(c.len() >= a.rows * b.cols, "output too small");
    // SAFETY: the asserts above keep every strided access inside the slices; c is exclusively
    // borrowed and does not alias a or b.
    unsafe {
        gemm::gemm(
            a.rows,
            b.cols,
            a.cols,
            c.as_mut_ptr(),
            1,
            b.cols as isize,
            beta != 0.0,
            a.data.as_ptr(),
            a.cs as isize,
            a.rs as isize,
            b.data.as_ptr(),
            b.cs as isize,
            b.rs as isize,
            beta,
            alpha,
            false,
            false,
            false,
            gemm::Parallelism::None,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_computed_product_and_transpose() {
        let a = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]; // 2×3
        let b = [1.0, 0.0, 0.0, 1.0, 1.0, 1.0]; // 3×2
        let mut c = [10.0; 4];
        gemm_f32(1.0, View::rows(&a, 2, 3), View::rows(&b, 3, 2), 1.0, &mut c);
        assert_eq!(c, [14.0, 15.0, 20.0, 21.0]);
        let mut ata = [0.0; 9];
        gemm_f32(1.0, View::rows(&a, 2, 3).t(), View::rows(&a, 2, 3), 0.0, &mut ata);
        assert_eq!(ata, [17.0, 22.0, 27.0, 22.0, 29.0, 36.0, 27.0, 36.0, 45.0]);
    }
}

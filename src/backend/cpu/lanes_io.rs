//! Moving a block of environments between the buffers and lane values.
//!
//! A struct-of-arrays row (`x[k · n_envs + e]`) holds a block's values of one quantity side by
//! side: one load. A row-major buffer (`(n_envs, dim)`: observations, actions) holds them `dim`
//! apart: a transpose through a small stack array. The last block of a batch may be partial
//! (`n_envs` not a multiple of the lane width): its missing lanes repeat the last environment,
//! so they compute finite values that are never stored.

use crate::env::observation::MAX_OBS_DIM;
use crate::math::lane::MAX_LANES;
use crate::math::{Lane, Real};

/// Lanes from `src` (one value per environment, `1..=L::WIDTH` of them).
#[inline(always)]
pub fn load<L: Lane>(src: &[Real]) -> L {
    if src.len() == L::WIDTH {
        L::load(src)
    } else {
        let mut padded = [src[src.len() - 1]; MAX_LANES];
        padded[..src.len()].copy_from_slice(src);
        L::load(&padded)
    }
}

/// The first `dst.len()` lanes of `x` into `dst`.
#[inline(always)]
pub fn store<L: Lane>(x: L, dst: &mut [Real]) {
    if dst.len() == L::WIDTH {
        x.store(dst)
    } else {
        let all = to_array(x);
        dst.copy_from_slice(&all[..dst.len()]);
    }
}

/// All lanes of `x` (the first `L::WIDTH` entries).
#[inline(always)]
pub fn to_array<L: Lane>(x: L) -> [Real; MAX_LANES] {
    let mut a = [0.0; MAX_LANES];
    x.store(&mut a);
    a
}

/// Columns `0..cols.len()` of the rows in `src` (row-major, `cols.len()` values a row, one row
/// per environment), as lanes.
#[inline(always)]
pub fn load_rows<L: Lane>(src: &[Real], cols: &mut [L]) {
    let dim = cols.len();
    let rows = src.len() / dim;
    if L::WIDTH == 1 {
        for (c, x) in cols.iter_mut().enumerate() {
            *x = L::load(&src[c..]);
        }
        return;
    }
    for (c, x) in cols.iter_mut().enumerate() {
        let mut column = [0.0; MAX_LANES];
        for (l, v) in column.iter_mut().enumerate() {
            *v = src[l.min(rows - 1) * dim + c];
        }
        *x = L::load(&column);
    }
}

/// The inverse of [`load_rows`]: lane columns `cols` into the rows of `dst` (one row per valid
/// lane).
#[inline(always)]
pub fn store_rows<L: Lane>(cols: &[L], dst: &mut [Real]) {
    let dim = cols.len();
    assert!(dim <= MAX_OBS_DIM);
    if L::WIDTH == 1 {
        for (c, x) in cols.iter().enumerate() {
            x.store(&mut dst[c..]);
        }
        return;
    }
    let mut columns = [[0.0; MAX_LANES]; MAX_OBS_DIM];
    for (column, x) in columns.iter_mut().zip(cols) {
        x.store(column);
    }
    for (l, row) in dst.chunks_exact_mut(dim).enumerate() {
        for (v, column) in row.iter_mut().zip(&columns) {
            *v = column[l];
        }
    }
}

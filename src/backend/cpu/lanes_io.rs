//! Moving a block of environments between the buffers and lane values.
//!
//! A struct-of-arrays row (`x[k · n_envs + e]`) holds a block's values of one quantity side by
//! side: one load. A row-major buffer (`(n_envs, dim)`: observations, actions) holds them `dim`
//! apart: a transpose through a small stack array. The last block of a batch may be partial
//! (`n_envs` not a multiple of the lane width): its missing lanes repeat the last environment,
//! so they compute finite values that are never stored.

use std::mem::MaybeUninit;

use crate::collision::spheres::MAX_LINKS;
use crate::env::observation::MAX_OBS_DIM;
use crate::math::lane::MAX_LANES;
use crate::math::{Iso, Lane, Real, Transform, Vec3, Vector3};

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

/// Lane `l`'s transform of every one of `frames` for the lanes `l < valid`: `out[l][k]` is lane
/// `l` of `frames[k]`. Returns lane `l`'s transforms as `&out[l][..frames.len()]` through
/// [`lane_frames`].
#[inline(always)]
pub fn split_frames<L: Lane>(frames: &[L::Iso], valid: usize, out: &mut [[MaybeUninit<Iso>; MAX_LINKS]; MAX_LANES]) {
    for (k, f) in frames.iter().enumerate() {
        let [x, y, z] = f.axes();
        let t = f.translation();
        let mut c = [[0.0; MAX_LANES]; 12];
        for (i, v) in
            [x.x(), x.y(), x.z(), y.x(), y.y(), y.z(), z.x(), z.y(), z.z(), t.x(), t.y(), t.z()].into_iter().enumerate()
        {
            v.store(&mut c[i]);
        }
        for (l, lane) in out.iter_mut().enumerate().take(valid) {
            let v = |i: usize| Vec3::new(c[i][l], c[i + 1][l], c[i + 2][l]);
            lane[k].write(Iso::from_cols(v(0), v(3), v(6), v(9)));
        }
    }
}

/// Lane `l`'s first `links` transforms as [`split_frames`] wrote them.
///
/// # Safety
/// `split_frames` wrote `out[l][..links]` (`l < valid`, `links <= frames.len()` there).
#[inline(always)]
pub unsafe fn lane_frames(out: &[[MaybeUninit<Iso>; MAX_LINKS]; MAX_LANES], l: usize, links: usize) -> &[Iso] {
    // SAFETY: the entries are initialised (the caller's promise); MaybeUninit<Iso> has Iso's layout.
    unsafe { std::slice::from_raw_parts(out[l].as_ptr().cast::<Iso>(), links) }
}

//! Shared mutable access to a slice from parallel tasks that write disjoint elements.
//!
//! The batched step processes each environment in exactly one task, and environment `e` only
//! touches indices that belong to `e` (`k * n_envs + e` of a struct-of-arrays buffer, or row `e`
//! of a row-major buffer). Rust cannot see that partition through strided indexing, so this
//! wrapper states it once, here, instead of at every write.

use std::marker::PhantomData;

/// A raw view of a mutable slice, shareable across threads.
pub struct ParSlice<'a, T> {
    ptr: *mut T,
    len: usize,
    _borrow: PhantomData<&'a mut [T]>,
}

// SAFETY: the view only hands out element access through `unsafe` methods whose contract is
// that no two tasks touch the same index.
unsafe impl<T: Send> Send for ParSlice<'_, T> {}
unsafe impl<T: Send> Sync for ParSlice<'_, T> {}

impl<'a, T: Copy> ParSlice<'a, T> {
    /// Wraps `s` for the duration of the borrow.
    pub fn new(s: &'a mut [T]) -> Self {
        ParSlice { ptr: s.as_mut_ptr(), len: s.len(), _borrow: PhantomData }
    }

    /// Reads element `i`.
    ///
    /// # Safety
    /// No other task writes `i` concurrently.
    #[inline]
    pub unsafe fn get(&self, i: usize) -> T {
        assert!(i < self.len);
        *self.ptr.add(i)
    }

    /// Writes element `i`.
    ///
    /// # Safety
    /// No other task reads or writes `i` concurrently.
    #[inline]
    pub unsafe fn set(&self, i: usize, v: T) {
        assert!(i < self.len);
        *self.ptr.add(i) = v;
    }

    /// The sub-slice `start..start + len` for exclusive use.
    ///
    /// # Safety
    /// No other task touches that range concurrently.
    #[inline]
    #[allow(clippy::mut_from_ref)]
    pub unsafe fn chunk(&self, start: usize, len: usize) -> &mut [T] {
        assert!(start + len <= self.len);
        std::slice::from_raw_parts_mut(self.ptr.add(start), len)
    }
}

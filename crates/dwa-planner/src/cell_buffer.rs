//! A growable buffer for the distance field's per-cell arrays, backed by 2 MB pages where the
//! operating system offers them (Linux transparent huge pages).
//!
//! Why: a 2000² field holds about 52 MB of per-cell arrays. Fresh memory reaches a process one
//! page at a time through page faults, about 13 000 of them with 4 KB pages and a few dozen
//! with 2 MB pages, so on a large grid the faults are a noticeable part of a build. Buffers
//! of at least one huge page are therefore aligned to 2 MB and advised as huge
//! (`madvise(MADV_HUGEPAGE)`); where that advice is not available the buffer works the same
//! with ordinary pages.
//!
//! It is a `Vec` with a chosen alignment (which `Vec` cannot have: it must free with the
//! element type's layout), limited to what the field needs: a fixed capacity, `resize`,
//! and slice access.

use std::alloc::{self, Layout};
use std::fmt;
use std::ops::{Deref, DerefMut};
use std::ptr::NonNull;

/// Size and alignment of a huge page (x86-64 and aarch64 with 4 KB base pages).
const HUGE_PAGE_BYTES: usize = 2 << 20;

/// A buffer of `Copy` values with a capacity fixed at creation.
pub(crate) struct CellBuffer<T: Copy> {
    /// Start of the allocation; dangling when it has no bytes.
    ptr: NonNull<T>,
    /// Initialised elements (the first `len`).
    len: usize,
    /// Elements the allocation holds.
    capacity: usize,
}

// SAFETY: the buffer owns its elements like a `Vec<T>` does.
unsafe impl<T: Copy + Send> Send for CellBuffer<T> {}
// SAFETY: shared access only reads, like `&[T]`.
unsafe impl<T: Copy + Sync> Sync for CellBuffer<T> {}

impl<T: Copy> CellBuffer<T> {
    /// An empty buffer with room for `capacity` elements.
    ///
    /// # Panics
    /// If the size overflows `isize` (as `Vec::with_capacity` does); aborts when out of memory.
    pub(crate) fn with_capacity(capacity: usize) -> Self {
        let layout = Self::layout(capacity);
        if layout.size() == 0 {
            return Self {
                ptr: NonNull::dangling(),
                len: 0,
                capacity,
            };
        }
        // SAFETY: the layout has a non-zero size.
        let raw = unsafe { alloc::alloc(layout) };
        let Some(ptr) = NonNull::new(raw.cast::<T>()) else {
            alloc::handle_alloc_error(layout)
        };
        advise_huge(raw, layout);
        Self {
            ptr,
            len: 0,
            capacity,
        }
    }

    /// `len` copies of `value`.
    pub(crate) fn filled(len: usize, value: T) -> Self {
        let mut buffer = Self::with_capacity(len);
        buffer.resize(len, value);
        buffer
    }

    /// The allocation for `capacity` elements: huge-page aligned from one huge page up.
    fn layout(capacity: usize) -> Layout {
        let Some(layout) = Layout::array::<T>(capacity).ok() else {
            panic!("cell buffer of {capacity} elements overflows the address space");
        };
        if layout.size() < HUGE_PAGE_BYTES {
            return layout;
        }
        match layout.align_to(HUGE_PAGE_BYTES) {
            Ok(aligned) => aligned,
            Err(_) => layout,
        }
    }

    /// Grows to `new_len` elements, the new ones `value`, or shrinks to it.
    ///
    /// # Panics
    /// If `new_len` exceeds the capacity.
    pub(crate) fn resize(&mut self, new_len: usize, value: T) {
        assert!(
            new_len <= self.capacity,
            "cell buffer resized to {new_len} beyond its capacity {}",
            self.capacity
        );
        for k in self.len..new_len {
            // SAFETY: `k < capacity`, inside the allocation; `T: Copy` needs no drop.
            unsafe { self.ptr.as_ptr().add(k).write(value) };
        }
        self.len = new_len;
    }
}

impl<T: Copy> CellBuffer<T> {
    /// Asks the processor to bring element `index` into the cache ahead of its use (only a
    /// hint: nothing is read and nothing changes; an index past the end is ignored).
    #[inline(always)]
    pub(crate) fn prefetch(&self, index: usize) {
        #[cfg(all(target_arch = "x86_64", target_feature = "sse"))]
        if index < self.len {
            let at = self.ptr.as_ptr().wrapping_add(index).cast::<i8>();
            // SAFETY: SSE is enabled (the `cfg`); a prefetch neither reads the program's
            // memory nor faults, and the address lies inside the allocation.
            unsafe { std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(at) };
        }
        #[cfg(not(all(target_arch = "x86_64", target_feature = "sse")))]
        let _ = index;
    }
}

impl CellBuffer<bool> {
    /// The flags as bytes (0 or 1), for reading eight at a time.
    pub(crate) fn as_bytes(&self) -> &[u8] {
        // SAFETY: `bool` has the size and alignment of `u8` and every `bool` is a valid `u8`;
        // the shared borrow keeps the flags from changing meanwhile.
        unsafe { std::slice::from_raw_parts(self.ptr.as_ptr().cast::<u8>(), self.len) }
    }
}

impl<T: Copy> Deref for CellBuffer<T> {
    type Target = [T];

    fn deref(&self) -> &[T] {
        // SAFETY: the first `len` elements are initialised; the pointer is aligned and
        // non-null (dangling only with no bytes).
        unsafe { std::slice::from_raw_parts(self.ptr.as_ptr(), self.len) }
    }
}

impl<T: Copy> DerefMut for CellBuffer<T> {
    fn deref_mut(&mut self) -> &mut [T] {
        // SAFETY: as in `deref`, and `&mut self` makes the access unique.
        unsafe { std::slice::from_raw_parts_mut(self.ptr.as_ptr(), self.len) }
    }
}

impl<T: Copy> Drop for CellBuffer<T> {
    fn drop(&mut self) {
        let layout = Self::layout(self.capacity);
        if layout.size() != 0 {
            // SAFETY: allocated in `with_capacity` with this same layout.
            unsafe { alloc::dealloc(self.ptr.as_ptr().cast(), layout) };
        }
    }
}

impl<T: Copy> Clone for CellBuffer<T> {
    fn clone(&self) -> Self {
        let mut copy = Self::with_capacity(self.capacity);
        for (k, &value) in self.iter().enumerate() {
            // SAFETY: `k < len ≤ capacity`.
            unsafe { copy.ptr.as_ptr().add(k).write(value) };
        }
        copy.len = self.len;
        copy
    }
}

impl<T: Copy + fmt::Debug> fmt::Debug for CellBuffer<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_list().entries(self.iter()).finish()
    }
}

impl<T: Copy + PartialEq> PartialEq for CellBuffer<T> {
    fn eq(&self, other: &Self) -> bool {
        **self == **other
    }
}

/// Asks the kernel to back `layout` bytes at `ptr` with huge pages (only an advice: failure,
/// or a kernel without transparent huge pages, changes nothing but speed).
#[cfg(target_os = "linux")]
fn advise_huge(ptr: *mut u8, layout: Layout) {
    if layout.size() >= HUGE_PAGE_BYTES {
        // SAFETY: the range is one live allocation of ours; the advice does not change its
        // contents or validity.
        unsafe { libc::madvise(ptr.cast(), layout.size(), libc::MADV_HUGEPAGE) };
    }
}

#[cfg(not(target_os = "linux"))]
fn advise_huge(_ptr: *mut u8, _layout: Layout) {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grows_shrinks_and_clones_like_a_vec() {
        for capacity in [0, 1, 7, 300_000, (HUGE_PAGE_BYTES / 2) + 3] {
            let mut buffer = CellBuffer::<u16>::with_capacity(capacity);
            let mut reference = Vec::new();
            assert!(buffer.is_empty());
            let half = capacity / 2;
            buffer.resize(half, 7);
            reference.resize(half, 7);
            for (k, (b, r)) in buffer.iter_mut().zip(reference.iter_mut()).enumerate() {
                *b = k as u16;
                *r = k as u16;
            }
            buffer.resize(capacity, 9);
            reference.resize(capacity, 9);
            assert_eq!(&buffer[..], &reference[..]);
            let copy = buffer.clone();
            assert_eq!(copy, buffer);
            buffer.resize(half / 2, 0);
            reference.truncate(half / 2);
            assert_eq!(&buffer[..], &reference[..]);
            assert_eq!(copy.len(), capacity);
        }
    }

    #[test]
    fn large_buffers_are_huge_page_aligned() {
        let buffer = CellBuffer::<[i16; 8]>::filled(HUGE_PAGE_BYTES / 16 + 1, [1; 8]);
        assert_eq!(buffer.as_ptr() as usize % HUGE_PAGE_BYTES, 0);
        assert!(buffer.iter().all(|&v| v == [1; 8]));
        let small = CellBuffer::<u8>::filled(100, 3);
        assert_eq!(&small[..], &[3; 100][..]);
    }

    #[test]
    fn flags_read_as_bytes() {
        let mut flags = CellBuffer::filled(10, false);
        flags[3] = true;
        flags[9] = true;
        let expected: Vec<u8> = flags.iter().map(|&f| u8::from(f)).collect();
        assert_eq!(flags.as_bytes(), &expected[..]);
    }

    #[test]
    #[should_panic(expected = "beyond its capacity")]
    fn resizing_past_the_capacity_panics() {
        CellBuffer::<u8>::with_capacity(4).resize(5, 0);
    }
}

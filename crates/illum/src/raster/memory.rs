//! Memory traffic: runs of one value (the background) written with
//! non-temporal stores (a frame is written once per frame and not read
//! back by the rasterizer, so storing past the caches saves reading each
//! line in before overwriting it), and prefetches of what a loop will
//! read a little later.

/// `dst.fill(value)`, streamed where the pixel is 4 bytes and the run is
/// long; [`fence`] before other threads read the frame.
#[inline]
pub fn fill<P: Copy>(dst: &mut [P], value: P) {
    #[cfg(target_arch = "x86_64")]
    if size_of::<P>() == 4 && align_of::<P>() <= 4 && dst.len() >= 16 {
        use std::arch::x86_64::{__m128i, _mm_set1_epi32, _mm_stream_si128};
        let address = dst.as_ptr() as usize;
        if address.is_multiple_of(4) {
            // The pixels before the first 16-byte boundary, then four at a
            // time, then the rest.
            let head = ((16 - address % 16) % 16) / 4;
            let body = (dst.len() - head) / 4;
            let (start, rest) = dst.split_at_mut(head);
            start.fill(value);
            // SAFETY: P is 4 bytes without padding requirements beyond
            // its size (checked above), so its bits are one i32.
            let bits: i32 = unsafe { std::mem::transmute_copy(&value) };
            let lanes = rest.as_mut_ptr() as *mut __m128i;
            for i in 0..body {
                // SAFETY: `lanes` is 16-byte aligned, and the `body` blocks
                // of 16 bytes lie within `rest`; SSE2 is part of x86_64.
                unsafe { _mm_stream_si128(lanes.add(i), _mm_set1_epi32(bits)) };
            }
            rest[body * 4..].fill(value);
            return;
        }
    }
    dst.fill(value)
}

/// Orders the streamed stores of this thread before its later stores (and
/// so before another thread can see the work as done).
#[inline]
pub fn fence() {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: SSE is part of x86_64.
    unsafe {
        std::arch::x86_64::_mm_sfence()
    };
}

/// Asks for the cache line holding `value` to be loaded: for scattered
/// reads known a few iterations ahead (a tile's triangles).
#[inline(always)]
pub fn prefetch<T>(value: &T) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: a prefetch has no effect on memory; SSE is part of x86_64.
    unsafe {
        use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        _mm_prefetch::<_MM_HINT_T0>(value as *const T as *const i8)
    };
    #[cfg(not(target_arch = "x86_64"))]
    let _ = value; // a hint only: nothing to do elsewhere
}

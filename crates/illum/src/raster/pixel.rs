//! What the rasterizer writes into the frame: the radiance of a pixel
//! converted to the frame's pixel type, one pixel or eight at a time.

use crate::lanes::{F8, WIDTH};
use crate::spectrum::Rgb;

/// A frame's pixel type and how radiance becomes it. Any `Fn(Rgb) -> P`
/// is one (for example `|l| l` for a radiance frame).
pub trait PixelFormat: Sync {
    type Pixel: Copy + Send + Sync;

    /// The pixel showing radiance `l`.
    fn pixel(&self, l: Rgb) -> Self::Pixel;

    /// The pixels of the first `out.len()` (at most eight) lanes of the
    /// radiance lanes `l` (red, green, blue): [`PixelFormat::pixel`] of
    /// each.
    #[inline]
    fn pixels(&self, l: &[F8; 3], out: &mut [Self::Pixel]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.pixel(Rgb::new(l[0].0[i], l[1].0[i], l[2].0[i]));
        }
    }
}

impl<P: Copy + Send + Sync, F: Fn(Rgb) -> P + Sync> PixelFormat for F {
    type Pixel = P;

    #[inline]
    fn pixel(&self, l: Rgb) -> P {
        self(l)
    }
}

/// 8-bit RGBA as an OpenGL UNORM8 framebuffer stores it: each channel
/// ⌊255 · clamp(v, 0, 1) + ½⌋ of the linear value (no gamma), alpha 255.
#[derive(Clone, Copy, Debug, Default)]
pub struct Rgba8;

/// 255 v + ½ truncated, clamped to [0, 255] (NaN to 0).
#[inline(always)]
fn unorm(v: f32) -> u8 {
    // `as` saturates (NaN to 0), which is the clamp.
    (v * 255.0 + 0.5) as u8
}

impl PixelFormat for Rgba8 {
    type Pixel = [u8; 4];

    #[inline]
    fn pixel(&self, l: Rgb) -> [u8; 4] {
        [unorm(l.r), unorm(l.g), unorm(l.b), 255]
    }

    #[inline(always)]
    fn pixels(&self, l: &[F8; 3], out: &mut [[u8; 4]]) {
        let mut packed = [[0u8; 4]; WIDTH];
        #[cfg(target_arch = "x86_64")]
        {
            use std::arch::x86_64::*;
            // SAFETY: SSE2 is part of x86_64; the loads read the 32-byte
            // lanes and the stores write the 32-byte `packed`.
            unsafe {
                for half in 0..2 {
                    // The same arithmetic as `unorm` (no fused multiply-add);
                    // max(x, 0) is 0 for NaN x, as `as` makes it.
                    let channel = |c: &F8| {
                        let v = _mm_loadu_ps(c.0.as_ptr().add(4 * half));
                        let x = _mm_add_ps(_mm_mul_ps(v, _mm_set1_ps(255.0)), _mm_set1_ps(0.5));
                        let x = _mm_min_ps(_mm_max_ps(x, _mm_setzero_ps()), _mm_set1_ps(255.0));
                        _mm_cvttps_epi32(x)
                    };
                    let (r, g, b) = (channel(&l[0]), channel(&l[1]), channel(&l[2]));
                    let rgba = _mm_or_si128(
                        _mm_or_si128(r, _mm_slli_epi32(g, 8)),
                        _mm_or_si128(_mm_slli_epi32(b, 16), _mm_set1_epi32(-0x0100_0000)),
                    );
                    _mm_storeu_si128(packed.as_mut_ptr().add(4 * half) as *mut __m128i, rgba);
                }
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        for (i, p) in packed.iter_mut().enumerate() {
            *p = self.pixel(Rgb::new(l[0].0[i], l[1].0[i], l[2].0[i]));
        }
        // A copy of a variable length becomes a call: eight pixels as one
        // fixed-size copy, fewer element by element.
        match <&mut [[u8; 4]; WIDTH]>::try_from(&mut *out) {
            Ok(all) => *all = packed,
            Err(_) => {
                for (o, p) in out.iter_mut().zip(packed) {
                    *o = p;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eight_rgba8_pixels_are_the_pixels_one_at_a_time() {
        // Rounding at every step of 1/255, the clamps, and NaN.
        let values: Vec<f32> = (-20..300)
            .flat_map(|i| {
                let v = i as f32 / 255.0;
                [v, v + 0.5 / 255.0, v - 1e-7]
            })
            .chain([f32::NAN, f32::INFINITY, f32::NEG_INFINITY, 1e30])
            .collect();
        for chunk in values.chunks(WIDTH) {
            let lane = |k: usize| F8::from_fn(|i| chunk[(i + k) % chunk.len()]);
            let l = [lane(0), lane(1), lane(2)];
            let mut out = [[0u8; 4]; WIDTH];
            Rgba8.pixels(&l, &mut out[..chunk.len()]);
            for (i, o) in out[..chunk.len()].iter().enumerate() {
                let want = Rgba8.pixel(Rgb::new(l[0].0[i], l[1].0[i], l[2].0[i]));
                assert_eq!(*o, want, "{:?}", [l[0].0[i], l[1].0[i], l[2].0[i]]);
            }
        }
        assert_eq!(Rgba8.pixel(Rgb::new(0.5, 1.0, 0.0)), [128, 255, 0, 255]);
        assert_eq!(Rgba8.pixel(Rgb::new(-1.0, 2.0, f32::NAN)), [0, 255, 0, 255]);
    }
}

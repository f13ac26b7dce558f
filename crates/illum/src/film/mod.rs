//! The film: linear HDR accumulation per pixel (a box filter: each pixel is
//! the plain mean of its samples), and output by file extension ([`write()`]).
//!
//! Samples that are not finite (NaN or ±∞) are never accumulated; they are
//! counted instead, so no image ever holds a NaN or infinite pixel.

mod checkpoint;
mod part;
mod read;
mod write;

pub use checkpoint::{decode_checkpoint, read_checkpoint, write_checkpoint};
pub use part::{Part, TILE};

pub use read::{
    Image, MAX_IMAGE_PIXELS, decode_exr, decode_image, decode_pfm, extension, read_image,
};
pub use write::{OutputOptions, encode_8bit, encode_png, write, write_bytes, write_part};

use crate::spectrum::Rgb;

/// Per-pixel sums of sample values and sample counts.
#[derive(Clone, Debug, PartialEq)]
pub struct Film {
    pub width: u32,
    pub height: u32,
    sum: Vec<[f64; 3]>,
    count: Vec<u32>,
    /// Samples taken per pixel, rejected ones included (where a resumed
    /// render goes on).
    taken: Vec<u32>,
    /// Samples rejected because they were not finite.
    pub rejected: u64,
}

impl Film {
    pub fn new(width: u32, height: u32) -> Self {
        let n = width as usize * height as usize;
        Self {
            width,
            height,
            sum: vec![[0.0; 3]; n],
            count: vec![0; n],
            taken: vec![0; n],
            rejected: 0,
        }
    }

    fn index(&self, x: u32, y: u32) -> usize {
        y as usize * self.width as usize + x as usize
    }

    /// Adds one sample to pixel (x, y); a non-finite sample is rejected.
    #[inline]
    pub fn add_sample(&mut self, x: u32, y: u32, l: Rgb) {
        let i = self.index(x, y);
        self.taken[i] += 1;
        if !l.is_finite() {
            self.rejected += 1;
            return;
        }
        for (s, v) in self.sum[i].iter_mut().zip(l.to_array()) {
            *s += v as f64;
        }
        self.count[i] += 1;
    }

    /// The mean of the samples of pixel (x, y); black without samples.
    pub fn pixel(&self, x: u32, y: u32) -> Rgb {
        let i = self.index(x, y);
        match self.count[i] {
            0 => Rgb::BLACK,
            n => {
                let s = self.sum[i];
                let inv = 1.0 / n as f64;
                Rgb::new(
                    (s[0] * inv) as f32,
                    (s[1] * inv) as f32,
                    (s[2] * inv) as f32,
                )
            }
        }
    }

    /// All pixel means in row-major order, top row first.
    pub fn pixels(&self) -> Vec<Rgb> {
        (0..self.height)
            .flat_map(|y| (0..self.width).map(move |x| (x, y)))
            .map(|(x, y)| self.pixel(x, y))
            .collect()
    }

    /// Copies the accumulation of `tile` (a film of its own) into this film
    /// with its top-left corner at (x0, y0).
    pub fn merge_tile(&mut self, x0: u32, y0: u32, tile: &Film) {
        for ty in 0..tile.height {
            for tx in 0..tile.width {
                let (i, j) = (self.index(x0 + tx, y0 + ty), tile.index(tx, ty));
                for c in 0..3 {
                    self.sum[i][c] += tile.sum[j][c];
                }
                self.count[i] += tile.count[j];
                self.taken[i] += tile.taken[j];
            }
        }
        self.rejected += tile.rejected;
    }

    /// The `width × height` region of this film at (x0, y0), as a film.
    pub fn crop(&self, x0: u32, y0: u32, width: u32, height: u32) -> Film {
        let mut out = Film::new(width, height);
        for y in 0..height {
            for x in 0..width {
                let (i, j) = (out.index(x, y), self.index(x0 + x, y0 + y));
                out.sum[i] = self.sum[j];
                out.count[i] = self.count[j];
                out.taken[i] = self.taken[j];
                out.rejected += (self.taken[j] - self.count[j]) as u64;
            }
        }
        out
    }

    /// All samples taken, rejected ones included.
    pub fn taken_total(&self) -> u64 {
        self.taken.iter().map(|&t| t as u64).sum()
    }

    /// The most samples taken at one pixel, rejected ones included.
    pub fn taken_max(&self) -> u32 {
        self.taken.iter().copied().max().unwrap_or(0)
    }

    /// The samples taken at pixel (x, y), rejected ones included.
    pub fn taken(&self, x: u32, y: u32) -> u32 {
        self.taken[self.index(x, y)]
    }

    /// The total number of accumulated samples.
    pub fn sample_count(&self) -> u64 {
        self.count.iter().map(|&c| c as u64).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pixel_is_the_mean_and_non_finite_samples_are_rejected() {
        let mut f = Film::new(2, 1);
        f.add_sample(0, 0, Rgb::new(1.0, 2.0, 3.0));
        f.add_sample(0, 0, Rgb::new(3.0, 2.0, 1.0));
        f.add_sample(0, 0, Rgb::new(f32::NAN, 0.0, 0.0));
        f.add_sample(0, 0, Rgb::new(f32::INFINITY, 0.0, 0.0));
        assert_eq!(f.pixel(0, 0), Rgb::new(2.0, 2.0, 2.0));
        assert_eq!(f.pixel(1, 0), Rgb::BLACK);
        assert_eq!(f.rejected, 2);
        assert_eq!(f.sample_count(), 2);
    }
}

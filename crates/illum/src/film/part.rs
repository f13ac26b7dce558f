//! The square tiles a film is rendered in, and the parts of an image that
//! separate processes render (bands of whole rows of tiles, joined by
//! `illum merge`).

/// Tile side in pixels.
pub const TILE: u32 = 32;

/// Part `index` of `count` of an image: a band of whole rows of tiles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Part {
    pub index: u32,
    pub count: u32,
}

impl Part {
    pub const WHOLE: Self = Self { index: 0, count: 1 };

    /// The rows [y0, y1) of an image of `height` rows this part renders:
    /// tile rows ⌊i R / N⌋ .. ⌊(i + 1) R / N⌋ of the R = ⌈height / TILE⌉.
    pub fn rows(&self, height: u32) -> (u32, u32) {
        let r = height.div_ceil(TILE) as u64;
        let band = |i: u64| ((i * r / self.count as u64) as u32 * TILE).min(height);
        (band(self.index as u64), band(self.index as u64 + 1))
    }
}

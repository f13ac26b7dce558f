//! The square tiles a film is rendered in, and the parts of an image that
//! separate processes render (bands of whole rows of tiles, joined by
//! `illum merge`).

/// The layer-name prefix of a part file.
const PART_PREFIX: &str = "illum part ";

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

    /// The layer name of this part's file: `illum part I/N of RENDER`, where
    /// RENDER (the scene's fingerprint, in hex) tells parts of one render
    /// from those of another.
    pub fn layer_name(&self, render: u64) -> String {
        format!(
            "{PART_PREFIX}{}/{} of {render:016x}",
            self.index, self.count
        )
    }

    /// The part and render a [`Part::layer_name`] names.
    pub fn from_layer_name(name: &str) -> Option<(Self, u64)> {
        let (part, render) = name.strip_prefix(PART_PREFIX)?.split_once(" of ")?;
        let (i, n) = part.split_once('/')?;
        let part = Self {
            index: i.parse().ok()?,
            count: n.parse().ok()?,
        };
        let render = u64::from_str_radix(render, 16).ok()?;
        (part.count > 0 && part.index < part.count).then_some((part, render))
    }

    /// The rows [y0, y1) of an image of `height` rows this part renders:
    /// tile rows ⌊i R / N⌋ .. ⌊(i + 1) R / N⌋ of the R = ⌈height / TILE⌉.
    pub fn rows(&self, height: u32) -> (u32, u32) {
        let r = height.div_ceil(TILE) as u64;
        let band = |i: u64| ((i * r / self.count as u64) as u32 * TILE).min(height);
        (band(self.index as u64), band(self.index as u64 + 1))
    }
}

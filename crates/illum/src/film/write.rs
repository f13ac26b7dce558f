//! Image output, chosen by the file extension:
//!
//! - `.exr`: linear float32 RGB (OpenEXR), the pixel means as they are;
//! - `.pfm`: linear float32 RGB (portable float map, little-endian);
//! - `.png`: 8-bit sRGB: each linear value is scaled by 2^exposure, clamped
//!   to [0, 1], encoded with the sRGB transfer function and quantized, by
//!   rounding or (with `dither`) by adding uniform noise of one step before
//!   truncation, which removes banding in smooth gradients.

use std::path::Path;

use super::read::extension;
use super::{Film, Part};
use crate::error::{Error, Result};
use crate::sampling::hash_to_unit;
use crate::spectrum::{Rgb, srgb};

/// How to turn linear radiance into an 8-bit image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutputOptions {
    /// Exposure in stops: values are multiplied by 2^exposure (PNG only).
    pub exposure: f32,
    /// Dither instead of rounding (PNG only).
    pub dither: bool,
}

impl Default for OutputOptions {
    fn default() -> Self {
        Self {
            exposure: 0.0,
            dither: false,
        }
    }
}

/// The supported extensions.
pub const EXTENSIONS: &[&str] = &["png", "exr", "pfm"];

/// Writes the film to `path` in the format its extension names.
pub fn write(film: &Film, path: &Path, options: &OutputOptions) -> Result<()> {
    let err = image_error(path);
    if !options.exposure.is_finite() {
        return Err(err(format!(
            "exposure must be a finite number, not {}",
            options.exposure
        )));
    }
    let pixels = film.pixels();
    match extension(path).as_deref() {
        Some("png") => write_png(film, &pixels, path, options),
        Some("exr") => write_exr_named(film, &pixels, path, None),
        Some("pfm") => write_pfm(film, &pixels, path),
        _ => Err(err(format!(
            "unknown image format; the extension must be one of: {}",
            EXTENSIONS.join(", ")
        ))),
    }
}

/// One linear channel value → an 8-bit sRGB code.
pub fn encode_8bit(linear: f32, scale: f32, dither: Option<f32>) -> u8 {
    let v = srgb::encode(linear * scale) * 255.0;
    let q = match dither {
        Some(u) => (v + u).floor(),
        None => v.round(),
    };
    q.clamp(0.0, 255.0) as u8
}

fn write_png(film: &Film, pixels: &[Rgb], path: &Path, o: &OutputOptions) -> Result<()> {
    let scale = o.exposure.exp2();
    let mut bytes = Vec::with_capacity(pixels.len() * 3);
    for (i, p) in pixels.iter().enumerate() {
        for (c, v) in p.to_array().into_iter().enumerate() {
            let u = o
                .dither
                .then(|| hash_to_unit(i as u64, c as u64, 0, 0x0D17_4E12));
            bytes.push(encode_8bit(v, scale, u));
        }
    }
    let png = encode_png(film.width, film.height, bytes).map_err(image_error(path))?;
    write_bytes(path, &png)
}

/// An 8-bit RGB image (`rgb`: width × height × 3 bytes, rows top to
/// bottom) as PNG bytes.
pub fn encode_png(width: u32, height: u32, rgb: Vec<u8>) -> Result<Vec<u8>, String> {
    let img = image::RgbImage::from_raw(width, height, rgb).ok_or("image size mismatch")?;
    let mut bytes = std::io::Cursor::new(Vec::new());
    img.write_to(&mut bytes, image::ImageFormat::Png)
        .map_err(|e| e.to_string())?;
    Ok(bytes.into_inner())
}

/// Writes `bytes` to `path`, every error reported (a full disk too: the
/// image codecs' own writers drop the error of their last flush).
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<()> {
    std::fs::write(path, bytes).map_err(|reason| Error::Io {
        path: path.to_path_buf(),
        reason,
    })
}

/// The bytes `write` writes, an EXR image: written with `non_parallel`,
/// so that the same image gives the same bytes (in parallel, the order of
/// the blocks in the file varied from run to run).
pub(super) fn exr_bytes(
    write: impl FnOnce(&mut std::io::Cursor<Vec<u8>>) -> exr::error::UnitResult,
) -> Result<Vec<u8>, String> {
    let mut bytes = std::io::Cursor::new(Vec::new());
    write(&mut bytes).map_err(|e| e.to_string())?;
    Ok(bytes.into_inner())
}

/// An OpenEXR file of the film whose layer is called `name`, if given.
fn write_exr_named(film: &Film, pixels: &[Rgb], path: &Path, name: Option<&str>) -> Result<()> {
    use exr::prelude::*;
    let w = film.width as usize;
    let channels = SpecificChannels::rgb(|p: Vec2<usize>| {
        let c = pixels[p.y() * w + p.x()];
        (c.r, c.g, c.b)
    });
    let attributes = match name {
        Some(n) => LayerAttributes::named(n),
        None => LayerAttributes::default(),
    };
    let layer = Layer::new(
        (w, film.height as usize),
        attributes,
        Encoding::FAST_LOSSLESS,
        channels,
    );
    let image = exr::image::Image::from_layer(layer);
    let bytes = exr_bytes(|out| image.write().non_parallel().to_buffered(out))
        .map_err(image_error(path))?;
    write_bytes(path, &bytes)
}

/// Writes part `part` of a film (see [`Part`]) as an EXR
/// whose layer name records the part ("illum part I/N"), for `merge`.
pub fn write_part(film: &Film, path: &Path, part: Part, render: u64) -> Result<()> {
    let err = image_error(path);
    if extension(path).as_deref() != Some("exr") {
        return Err(err("a part of an image is written as .exr".into()));
    }
    write_exr_named(film, &film.pixels(), path, Some(&part.layer_name(render)))
}

/// The error for a message about writing the image at `path`.
fn image_error(path: &Path) -> impl Fn(String) -> Error + '_ {
    |message| Error::Image {
        path: path.to_path_buf(),
        message,
    }
}

fn write_pfm(film: &Film, pixels: &[Rgb], path: &Path) -> Result<()> {
    let mut out = Vec::with_capacity(32 + pixels.len() * 12);
    // A negative scale marks little-endian data; rows run bottom to top.
    out.extend(format!("PF\n{} {}\n-1.0\n", film.width, film.height).bytes());
    let w = film.width as usize;
    for row in pixels.chunks_exact(w).rev() {
        for p in row {
            for v in p.to_array() {
                out.extend(v.to_le_bytes());
            }
        }
    }
    write_bytes(path, &out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn film() -> Film {
        let mut f = Film::new(3, 2);
        for y in 0..2 {
            for x in 0..3 {
                f.add_sample(x, y, Rgb::new(x as f32 * 0.25, y as f32 * 2.0, 0.18));
            }
        }
        f
    }

    #[test]
    fn exr_and_pfm_hold_the_linear_values() {
        let dir = std::env::temp_dir().join(format!("illum-film-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = film();
        let exr_path = dir.join("t.exr");
        write(&f, &exr_path, &OutputOptions::default()).unwrap();
        let img = exr::prelude::read_first_rgba_layer_from_file(
            &exr_path,
            |res, _| vec![[0.0f32; 3]; res.width() * res.height()],
            |px: &mut Vec<[f32; 3]>, pos, (r, g, b, _a): (f32, f32, f32, f32)| {
                px[pos.y() * 3 + pos.x()] = [r, g, b]
            },
        )
        .unwrap();
        let px = &img.layer_data.channel_data.pixels;
        assert_eq!(px[3 + 2], [0.5, 2.0, 0.18]);

        let pfm_path = dir.join("t.pfm");
        write(&f, &pfm_path, &OutputOptions::default()).unwrap();
        let bytes = std::fs::read(&pfm_path).unwrap();
        let header = b"PF\n3 2\n-1.0\n";
        assert_eq!(&bytes[..header.len()], header);
        // The first stored row is the bottom row (y = 1): pixel (0, 1) = (0, 2, 0.18).
        let v =
            |i: usize| f32::from_le_bytes(bytes[header.len() + 4 * i..][..4].try_into().unwrap());
        assert_eq!([v(0), v(1), v(2)], [0.0, 2.0, 0.18]);
        assert_eq!(bytes.len(), header.len() + 3 * 2 * 3 * 4);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_same_film_gives_the_same_exr_bytes() {
        // Compressed in parallel, the blocks' order in the file varied from
        // run to run; a film of many blocks, written five times.
        let mut f = Film::new(64, 200);
        for y in 0..200 {
            for x in 0..64 {
                f.add_sample(x, y, Rgb::new(x as f32 / 64.0, y as f32 / 200.0, 0.5));
            }
        }
        let dir = std::env::temp_dir().join(format!("illum-exr-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("f.exr");
        let bytes = || {
            write(&f, &path, &OutputOptions::default()).unwrap();
            std::fs::read(&path).unwrap()
        };
        let first = bytes();
        for _ in 0..4 {
            assert_eq!(bytes(), first);
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn png_codes_follow_the_srgb_curve() {
        // 0.18 linear → 0.4614 → 117.6 → 118; 1.0 → 255; above 1 clamps.
        assert_eq!(encode_8bit(0.18, 1.0, None), 118);
        assert_eq!(encode_8bit(1.0, 1.0, None), 255);
        assert_eq!(encode_8bit(7.0, 1.0, None), 255);
        assert_eq!(encode_8bit(0.0, 1.0, None), 0);
        // One stop of exposure doubles the linear value: 0.09 · 2 = 0.18.
        assert_eq!(encode_8bit(0.09, 2.0, None), 118);
        // Dither with u spreads 117.65 to 117 or 118 only.
        assert_eq!(encode_8bit(0.18, 1.0, Some(0.0)), 117);
        assert_eq!(encode_8bit(0.18, 1.0, Some(0.999)), 118);
    }

    #[test]
    fn unknown_extension_is_an_error_naming_the_file() {
        let e = write(&film(), Path::new("out.jpeg"), &OutputOptions::default()).unwrap_err();
        assert!(
            e.to_string().starts_with("out.jpeg: unknown image format"),
            "{e}"
        );
    }
}

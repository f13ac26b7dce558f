//! Reading linear float RGB images: OpenEXR (the first RGB(A) layer) and
//! portable float maps, for environment maps and image comparison.

use std::path::Path;

/// A linear RGB image, rows from the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    pub width: usize,
    pub height: usize,
    pub pixels: Vec<[f32; 3]>,
    /// The EXR layer's name, if it has one.
    pub name: Option<String>,
}

/// Reads an `.exr` or `.pfm` file (by its extension); the error names the file.
pub fn read_image(path: &Path) -> Result<Image, String> {
    let bytes = crate::files::read_input(path)
        .map_err(|e| format!("cannot open {}: {e}", path.display()))?;
    decode_image(&bytes, path).map_err(|e| format!("{}: {e}", path.display()))
}

/// A file's extension in lower case, which names its image format.
pub fn extension(path: &Path) -> Option<String> {
    path.extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
}

/// Decodes the bytes of an image whose format `name`'s extension gives.
pub fn decode_image(bytes: &[u8], name: &Path) -> Result<Image, String> {
    match extension(name).as_deref() {
        Some("exr") => decode_exr(bytes),
        Some("pfm") => decode_pfm(bytes),
        _ => Err("unknown image format; the extension must be .exr or .pfm".into()),
    }
}

/// The most pixels an image read may have: 16384 × 8192 (an environment
/// map of that size takes 1.5 GiB as f32 RGB).
pub const MAX_IMAGE_PIXELS: usize = 16384 * 8192;

/// An error if an image of `width` × `height` pixels exceeds
/// [`MAX_IMAGE_PIXELS`] (`what` names the image in the message).
fn check_pixels(what: &str, width: usize, height: usize) -> Result<(), String> {
    if width.saturating_mul(height) > MAX_IMAGE_PIXELS {
        return Err(format!(
            "{what} is {width}x{height} pixels, more than the {MAX_IMAGE_PIXELS} (16384x8192) an image may have"
        ));
    }
    Ok(())
}

/// The size (width, height) of every layer an OpenEXR file's header
/// declares, read before any pixel is: the data is compressed, so the
/// file's size does not bound what decoding it allocates. Tiles of more
/// pixels than their layer (and than 256 × 256) are refused: a tile is
/// allocated whole.
pub(super) fn exr_layer_sizes(bytes: &[u8]) -> Result<Vec<(usize, usize)>, String> {
    let meta = exr::meta::MetaData::read_from_buffered(std::io::Cursor::new(bytes), false)
        .map_err(|e| format!("cannot read the EXR header: {e}"))?;
    meta.headers
        .iter()
        .map(|header| {
            let (w, h) = (header.layer_size.width(), header.layer_size.height());
            if let exr::meta::BlockDescription::Tiles(t) = &header.blocks {
                let (tw, th) = (t.tile_size.width(), t.tile_size.height());
                if tw.saturating_mul(th) > (w * h).max(256 * 256) {
                    return Err(format!(
                        "the EXR tiles are {tw}x{th} pixels, more than the {w}x{h} image"
                    ));
                }
            }
            Ok((w, h))
        })
        .collect()
}

/// Checks the layer sizes of an OpenEXR file against [`MAX_IMAGE_PIXELS`].
fn check_exr_size(bytes: &[u8]) -> Result<(), String> {
    exr_layer_sizes(bytes)?
        .into_iter()
        .try_for_each(|(w, h)| check_pixels("the EXR image", w, h))
}

/// The first layer with R, G and B channels of an OpenEXR file.
pub fn decode_exr(bytes: &[u8]) -> Result<Image, String> {
    use exr::prelude::*;
    check_exr_size(bytes)?;
    let img = read()
        .no_deep_data()
        .largest_resolution_level()
        .rgba_channels(
            |res, _| (res.width(), vec![[0f32; 3]; res.width() * res.height()]),
            |(w, px): &mut (usize, Vec<[f32; 3]>), pos, (r, g, b, _a): (f32, f32, f32, f32)| {
                px[pos.y() * *w + pos.x()] = [r, g, b]
            },
        )
        .first_valid_layer()
        .all_attributes()
        .from_buffered(std::io::Cursor::new(bytes))
        .map_err(|e| format!("cannot read the EXR image: {e}"))?;
    let size = img.layer_data.size;
    let name = img
        .layer_data
        .attributes
        .layer_name
        .as_ref()
        .map(|t| t.to_string());
    let (_, pixels) = img.layer_data.channel_data.pixels;
    Ok(self::Image {
        width: size.width(),
        height: size.height(),
        pixels,
        name,
    })
}

/// A portable float map: `PF` (RGB) or `Pf` (grey), width and height, the
/// scale (negative: little-endian), then the rows from the bottom up.
pub fn decode_pfm(bytes: &[u8]) -> Result<Image, String> {
    let mut pos = 0;
    let mut token = || -> Result<&str, String> {
        while pos < bytes.len() && bytes[pos].is_ascii_whitespace() {
            pos += 1;
        }
        let start = pos;
        while pos < bytes.len() && !bytes[pos].is_ascii_whitespace() {
            pos += 1;
        }
        std::str::from_utf8(&bytes[start..pos])
            .ok()
            .filter(|t| !t.is_empty())
            .ok_or_else(|| "not a PFM file (truncated header)".to_string())
    };
    let channels = match token()? {
        "PF" => 3,
        "Pf" => 1,
        _ => return Err("not a PFM file (it must start with PF or Pf)".into()),
    };
    let mut dim = |what: &str| -> Result<usize, String> {
        token()?
            .parse::<usize>()
            .ok()
            .filter(|&v| v > 0)
            .ok_or_else(|| format!("bad PFM header: invalid {what}"))
    };
    let (width, height) = (dim("width")?, dim("height")?);
    let scale: f32 = token()?
        .parse()
        .ok()
        .filter(|s: &f32| s.is_finite() && *s != 0.0)
        .ok_or("bad PFM header: invalid scale")?;
    // Exactly one whitespace byte separates the header from the data.
    let data = &bytes[(pos + 1).min(bytes.len())..];
    check_pixels("bad PFM header: the image", width, height)?;
    let count = width * height * channels;
    // The data is all there before anything is allocated for it.
    if data.len() != 4 * count {
        let what = if data.len() < 4 * count {
            "truncated PFM data"
        } else {
            "PFM data longer than its header declares"
        };
        return Err(format!(
            "{what}: {width}x{height}x{channels} floats need {} bytes, found {}",
            4 * count,
            data.len()
        ));
    }
    let value = |i: usize| {
        let b: [u8; 4] = data[4 * i..4 * i + 4].try_into().expect("4 bytes");
        if scale < 0.0 {
            f32::from_le_bytes(b)
        } else {
            f32::from_be_bytes(b)
        }
    };
    let mut pixels = vec![[0f32; 3]; width * height];
    for row in 0..height {
        // Stored row `row` is image row height − 1 − row (bottom up).
        let y = height - 1 - row;
        for x in 0..width {
            let i = (row * width + x) * channels;
            pixels[y * width + x] = if channels == 3 {
                [value(i), value(i + 1), value(i + 2)]
            } else {
                [value(i); 3]
            };
        }
    }
    Ok(Image {
        width,
        height,
        pixels,
        name: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::film::{Film, OutputOptions, write};
    use crate::spectrum::Rgb;

    #[test]
    fn what_the_film_writes_reads_back_bit_for_bit() {
        let mut film = Film::new(3, 2);
        for (i, (x, y)) in [(0, 0), (1, 0), (2, 0), (0, 1), (1, 1), (2, 1)]
            .into_iter()
            .enumerate()
        {
            film.add_sample(x, y, Rgb::new(i as f32 * 0.7, 1e-3 / (i + 1) as f32, 42.5));
        }
        let dir = std::env::temp_dir().join(format!("illum-read-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for ext in ["exr", "pfm"] {
            let path = dir.join(format!("t.{ext}"));
            write(&film, &path, &OutputOptions::default()).unwrap();
            let img = read_image(&path).unwrap();
            assert_eq!((img.width, img.height), (3, 2), "{ext}");
            for y in 0..2 {
                for x in 0..3 {
                    let p = film.pixel(x, y);
                    assert_eq!(img.pixels[(y * 3 + x) as usize], [p.r, p.g, p.b], "{ext}");
                }
            }
        }
        // A truncated EXR is refused, at every length.
        let exr = dir.join("t.exr");
        write(&film, &exr, &OutputOptions::default()).unwrap();
        let bytes = std::fs::read(&exr).unwrap();
        for n in 0..bytes.len() {
            let err = decode_image(&bytes[..n], &exr).unwrap_err();
            assert!(err.contains("EXR"), "{n} bytes: {err}");
        }
        std::fs::remove_dir_all(&dir).unwrap();
        let err = read_image(Path::new("no/such.exr")).unwrap_err();
        assert!(err.contains("no/such.exr"), "{err}");
        let err = decode_image(b"PF\n2 2\n-1.0\n", Path::new("x.pfm")).unwrap_err();
        assert!(err.contains("truncated"), "{err}");
        assert!(
            decode_image(b"", Path::new("x.jpg"))
                .unwrap_err()
                .contains("extension")
        );
    }

    #[test]
    fn inputs_the_fuzzer_found_are_refused() {
        // fuzz/artifacts/pfm: 9555555 × 555555555559 × 3 floats fit in
        // usize, their 4-byte size did not (an overflow; in a release build
        // a wrapped size and a huge allocation).
        let header = b"PF\n9555555 555555555559\n65\n";
        let err = decode_pfm(header).unwrap_err();
        assert!(err.contains("more than the 134217728"), "{err}");
    }

    #[test]
    fn an_exr_header_of_a_huge_image_is_refused_before_allocating() {
        // A 2 × 2 image as the film writes it (64 × 64 tiles), then its
        // header changed.
        let mut film = Film::new(2, 2);
        film.add_sample(0, 0, Rgb::gray(1.0));
        let path = std::env::temp_dir().join(format!("illum-huge-{}.exr", std::process::id()));
        write(&film, &path, &OutputOptions::default()).unwrap();
        let written = std::fs::read(&path).unwrap();
        std::fs::remove_file(&path).unwrap();
        let changed = |key: &[u8], offset: usize, value: &[u8]| {
            let mut bytes = written.clone();
            let at = bytes.windows(key.len()).position(|w| w == key).unwrap() + key.len();
            bytes[at + offset..at + offset + value.len()].copy_from_slice(value);
            bytes
        };
        // fuzz/artifacts/exr: a header of 143 GB of pixels, allocated by
        // the pixel closure until the allocation failed (an abort); here
        // the data window says 100,000 × 100,000.
        let huge = changed(
            b"dataWindow\0box2i\0\x10\0\0\0",
            8,
            &[99_999i32.to_le_bytes(), 99_999i32.to_le_bytes()].concat(),
        );
        let err = decode_exr(&huge).unwrap_err();
        assert!(err.contains("100000x100000 pixels, more than the"), "{err}");
        // A checkpoint must be of the render's size, read from its header.
        let err = crate::film::decode_checkpoint(huge, (2, 2)).unwrap_err();
        assert!(
            err.contains("the checkpoint is 100000x100000, the render 2x2"),
            "{err}"
        );
        // fuzz/corpus/checkpoint: a 6.6 KB file whose tiles were 64 ×
        // 5767232 pixels took 1.7 GB and 2 s to refuse.
        let tall = changed(
            b"tiles\0tiledesc\0\x09\0\0\0",
            4,
            &5_767_232u32.to_le_bytes(),
        );
        for err in [
            decode_exr(&tall).unwrap_err(),
            crate::film::decode_checkpoint(tall, (2, 2)).unwrap_err(),
        ] {
            assert!(err.contains("tiles are 64x5767232 pixels"), "{err}");
        }
    }
}

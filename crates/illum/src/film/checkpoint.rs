//! Checkpoints: the exact state of a film in an OpenEXR file, so that a
//! render can be resumed with the bits it would have had uninterrupted.
//!
//! Besides the viewable means R, G, B, the file holds each pixel's f64 sums
//! as three f32 channels each (hi + mid + lo = the sum exactly: hi is the
//! sum rounded to f32, mid the rest rounded, lo the rest of that, which
//! fits), the sample count and the samples taken (exact in f32 below 2^24),
//! in its layer name the render's identity (spp, seed, part, resolution,
//! the scene's fingerprint), checked on resume, and a checksum of its data.

use std::path::Path;

use exr::prelude::*;

use super::Film;

const SUM: [&str; 9] = [
    "sum.R.0", "sum.R.1", "sum.R.2", "sum.G.0", "sum.G.1", "sum.G.2", "sum.B.0", "sum.B.1",
    "sum.B.2",
];

/// The attribute that holds [`checksum`], in hex.
const CHECKSUM: &str = "illumChecksum";

/// FNV-1a of the size and of the bits of the sums' parts, the counts and
/// the samples taken, as written: a damaged file that still decodes is
/// caught by it (OpenEXR has no checksum of its own).
fn checksum(width: u32, height: u32, data: &[&[f32]]) -> u64 {
    let mut h = crate::hash::Fnv1a::default();
    h.bytes(&width.to_le_bytes());
    h.bytes(&height.to_le_bytes());
    for channel in data {
        for v in *channel {
            h.bytes(&v.to_bits().to_le_bytes());
        }
    }
    h.0
}

/// Writes `film` with `identity` to `path` (.exr).
pub fn write_checkpoint(
    film: &Film,
    path: &Path,
    identity: &str,
) -> std::result::Result<(), String> {
    let n = film.sum.len();
    let means = film.pixels();
    let mut channels: Vec<AnyChannel<FlatSamples>> = Vec::new();
    for (c, name) in ["R", "G", "B"].iter().enumerate() {
        let v = means.iter().map(|m| m.to_array()[c]).collect();
        channels.push(AnyChannel::new(*name, FlatSamples::F32(v)));
    }
    let mut parts = vec![vec![0f32; n]; 9];
    for (i, s) in film.sum.iter().enumerate() {
        for c in 0..3 {
            let hi = s[c] as f32;
            let r1 = s[c] - hi as f64;
            let mid = r1 as f32;
            let lo = (r1 - mid as f64) as f32;
            parts[3 * c][i] = hi;
            parts[3 * c + 1][i] = mid;
            parts[3 * c + 2][i] = lo;
        }
    }
    let counts = |v: &[u32]| v.iter().map(|&c| c as f32).collect::<Vec<f32>>();
    let (count, taken) = (counts(&film.count), counts(&film.taken));
    let mut data: Vec<&[f32]> = parts.iter().map(Vec::as_slice).collect();
    data.extend([count.as_slice(), taken.as_slice()]);
    let mut attributes = LayerAttributes::named(identity);
    attributes.other.insert(
        Text::from(CHECKSUM),
        AttributeValue::Text(Text::from(
            format!("{:016x}", checksum(film.width, film.height, &data)).as_str(),
        )),
    );
    for (name, v) in SUM.iter().zip(parts) {
        channels.push(AnyChannel::new(*name, FlatSamples::F32(v)));
    }
    channels.push(AnyChannel::new("count", FlatSamples::F32(count)));
    channels.push(AnyChannel::new("taken", FlatSamples::F32(taken)));
    let layer = Layer::new(
        (film.width as usize, film.height as usize),
        attributes,
        Encoding::FAST_LOSSLESS,
        AnyChannels::sort(channels.into()),
    );
    let image = Image::from_layer(layer);
    let bytes = super::write::exr_bytes(|out| image.write().non_parallel().to_buffered(out))
        .map_err(|e| format!("{}: cannot write the checkpoint: {e}", path.display()))?;
    super::write::write_bytes(path, &bytes).map_err(|e| e.to_string())
}

/// Reads a checkpoint of a render of `size` (width, height): the film and
/// the identity it was written with.
pub fn read_checkpoint(
    path: &Path,
    size: (u32, u32),
) -> std::result::Result<(Film, String), String> {
    let bad = |m: String| format!("{}: {m}", path.display());
    let bytes = crate::files::read_input(path).map_err(|e| bad(format!("cannot open: {e}")))?;
    decode_checkpoint(bytes, size).map_err(bad)
}

/// A checkpoint of a render of `size` from the bytes of its file; a file
/// of another size is refused by its header, before anything is allocated.
pub fn decode_checkpoint(
    bytes: Vec<u8>,
    size: (u32, u32),
) -> std::result::Result<(Film, String), String> {
    for (w, h) in super::read::exr_layer_sizes(&bytes)? {
        if (w, h) != (size.0 as usize, size.1 as usize) {
            return Err(format!(
                "the checkpoint is {w}x{h}, the render {}x{}",
                size.0, size.1
            ));
        }
    }
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .first_valid_layer()
        .all_attributes()
        .from_buffered(std::io::Cursor::new(bytes))
        .map_err(|e| format!("cannot read the checkpoint: {e}"))?;
    let layer = &image.layer_data;
    let identity = layer
        .attributes
        .layer_name
        .as_ref()
        .map(|t| t.to_string())
        .ok_or_else(|| "not a checkpoint (no identity)".to_string())?;
    let (w, h) = (layer.size.width() as u32, layer.size.height() as u32);
    let pixels = w as usize * h as usize;
    let channel = |name: &str| -> std::result::Result<Vec<f32>, String> {
        let c = layer
            .channel_data
            .list
            .iter()
            .find(|c| c.name.to_string() == name)
            .ok_or_else(|| format!("not a checkpoint (no channel {name})"))?;
        match &c.sample_data {
            FlatSamples::F32(v) if v.len() == pixels => Ok(v.clone()),
            FlatSamples::F32(_) => Err(format!("channel {name} is not one sample per pixel")),
            _ => Err(format!("channel {name} is not 32-bit float")),
        }
    };
    let mut film = Film::new(w, h);
    let sums: Vec<Vec<f32>> = SUM
        .iter()
        .map(|n| channel(n))
        .collect::<std::result::Result<_, _>>()?;
    let (count, taken) = (channel("count")?, channel("taken")?);
    let mut data: Vec<&[f32]> = sums.iter().map(Vec::as_slice).collect();
    data.extend([count.as_slice(), taken.as_slice()]);
    let recorded = match layer.attributes.other.get(&Text::from(CHECKSUM)) {
        Some(AttributeValue::Text(t)) => u64::from_str_radix(&t.to_string(), 16).ok(),
        _ => None,
    };
    if recorded != Some(checksum(w, h, &data)) {
        return Err(
            "the checkpoint's data does not match its checksum (the file is damaged)".into(),
        );
    }
    for (i, sum) in film.sum.iter_mut().enumerate() {
        for (c, s) in sum.iter_mut().enumerate() {
            *s = sums[3 * c][i] as f64 + sums[3 * c + 1][i] as f64 + sums[3 * c + 2][i] as f64;
            if !s.is_finite() {
                return Err(format!("pixel {i}: a non-finite sum of samples"));
            }
        }
    }
    // Whole numbers, exact in f32.
    let whole = |i: usize, x: f32| {
        if (0.0..=16_777_216.0).contains(&x) && x.fract() == 0.0 {
            Ok(x as u32)
        } else {
            Err(format!(
                "pixel {i}: a sample count of {x} (not a whole number in 0..=2^24)"
            ))
        }
    };
    for i in 0..film.sum.len() {
        film.count[i] = whole(i, count[i])?;
        film.taken[i] = whole(i, taken[i])?;
        if film.count[i] > film.taken[i] {
            return Err(format!("pixel {i}: inconsistent sample counts"));
        }
        film.rejected += (film.taken[i] - film.count[i]) as u64;
    }
    Ok((film, identity))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::Rgb;
    use crate::test_support::Rng;

    #[test]
    fn a_checkpoint_holds_the_film_exactly() {
        let mut film = Film::new(5, 3);
        let mut rng = Rng::new(4);
        for k in 0..200u32 {
            let v = Rgb::new(rng.range(0.0, 100.0), rng.f32() * 1e-3, rng.range(0.0, 1e4));
            film.add_sample(
                k % 5,
                (k / 5) % 3,
                if k == 17 { Rgb::gray(f32::NAN) } else { v },
            );
        }
        let path = std::env::temp_dir().join(format!("illum-ck-{}.exr", std::process::id()));
        write_checkpoint(&film, &path, "illum checkpoint spp=4 seed=1").unwrap();
        let (back, identity) = read_checkpoint(&path, (5, 3)).unwrap();
        std::fs::remove_file(&path).unwrap();
        assert_eq!(identity, "illum checkpoint spp=4 seed=1");
        assert_eq!(back, film, "sums, counts and samples taken, bit for bit");
    }

    #[test]
    fn a_checkpoint_that_no_render_could_write_is_refused() {
        let path = std::env::temp_dir().join(format!("illum-ck-bad-{}.exr", std::process::id()));
        let decoded = |film: &Film| {
            write_checkpoint(film, &path, "id").unwrap();
            let bytes = std::fs::read(&path).unwrap();
            std::fs::remove_file(&path).unwrap();
            decode_checkpoint(bytes, (2, 2)).map(|_| ()).unwrap_err()
        };
        // A sum of ∞ would be an infinite pixel of the resumed image.
        let mut film = Film::new(2, 2);
        film.sum[3][1] = f64::INFINITY;
        assert!(decoded(&film).contains("pixel 3: a non-finite sum"));
        // 2^25 samples are not exact in the f32 channel.
        let mut film = Film::new(2, 2);
        film.taken[1] = 1 << 25;
        assert!(decoded(&film).contains("pixel 1: a sample count of 33554432"));
        film.taken[1] = 0;
        film.count[1] = 2;
        assert!(decoded(&film).contains("pixel 1: inconsistent"));
    }

    #[test]
    fn a_damaged_checkpoint_is_refused_or_reads_back_exactly() {
        // fuzz/artifacts/checkpoint: a damaged file that the EXR reader
        // decoded (in a release build) was resumed. Every byte of a
        // checkpoint changed in turn (+1: a value changes, the structure
        // stays): it reads back as written, or not at all.
        let mut film = Film::new(6, 3);
        for k in 0..40u32 {
            film.add_sample(k % 6, k % 3, Rgb::new(k as f32, 0.5, 1e3 / (k + 1) as f32));
        }
        let path = std::env::temp_dir().join(format!("illum-ck-dmg-{}.exr", std::process::id()));
        write_checkpoint(&film, &path, "id").unwrap();
        let bytes = std::fs::read(&path).unwrap();
        std::fs::remove_file(&path).unwrap();
        let mut refused = 0;
        for i in 0..bytes.len() {
            let mut damaged = bytes.clone();
            damaged[i] = damaged[i].wrapping_add(1);
            match decode_checkpoint(damaged, (6, 3)) {
                Ok((back, _)) => assert_eq!(back, film, "byte {i}"),
                Err(_) => refused += 1,
            }
        }
        assert!(refused > bytes.len() / 2, "{refused} of {}", bytes.len());
    }
}

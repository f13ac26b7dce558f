//! The scene reader on any text, with a tiny OBJ and PFM for the files a
//! scene names; a scene it accepts is rendered at 4 × 4 pixels, one sample,
//! by the renderer it asks for, and every pixel must be finite.
#![no_main]

use std::path::Path;
use std::sync::Once;

use libfuzzer_sys::fuzz_target;

const OBJ: &[u8] = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n";

fn pfm() -> Vec<u8> {
    let mut bytes = b"PF\n2 1\n-1\n".to_vec();
    for v in [0.5f32, 1.0, 2.0, 0.0, 0.25, 4.0] {
        bytes.extend(v.to_le_bytes());
    }
    bytes
}

fuzz_target!(|data: &[u8]| {
    static POOL: Once = Once::new();
    POOL.call_once(|| {
        let _ = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build_global();
    });
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let read_file = |rel: &Path| match rel.extension().and_then(|e| e.to_str()) {
        Some("obj") => Ok(OBJ.to_vec()),
        Some("pfm") => Ok(pfm()),
        _ => Err(format!("no file {}", rel.display())),
    };
    let Ok(mut scene) = illum::scene::parse_str(text, Path::new("fuzz.toml"), &read_file) else {
        return;
    };
    scene.camera = scene
        .camera
        .with_resolution(4, 4)
        .expect("4 x 4 is a resolution");
    scene.settings.spp = 1;
    scene.settings.trace.max_depth = scene.settings.trace.max_depth.min(4);
    if let Ok((film, _)) = illum::render::render(&scene, &|_, _| {}) {
        assert!(
            film.pixels().iter().all(|p| p.is_finite()),
            "a non-finite pixel"
        );
    }
});

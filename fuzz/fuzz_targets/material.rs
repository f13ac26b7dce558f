//! An inline material (`--material '…'`) on any text; a material it
//! accepts is evaluated at a few direction pairs, which must give finite,
//! non-negative values.
#![no_main]

use std::path::Path;

use glam::Vec3;
use illum::brdf::Brdf;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(m) = illum::scene::parse_material(text, Path::new("--material")) else {
        return;
    };
    let dirs = [
        Vec3::Z,
        Vec3::new(0.6, 0.0, 0.8),
        Vec3::new(-0.28, 0.96, 0.0),
    ];
    for wi in dirs {
        for wo in dirs {
            let f = m.model.eval(wi, wo);
            assert!(
                f.is_finite() && f.to_array().iter().all(|&c| c >= 0.0),
                "f_r = {f:?}"
            );
        }
    }
});

//! The OBJ reader on any bytes; a mesh it accepts has finite positions and
//! indices within them.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(mesh) = illum::scene::parse_obj(data) {
        assert!(mesh.positions.iter().all(|p| p.is_finite()));
        let n = mesh.positions.len() as u32;
        assert!(mesh.indices.iter().flatten().all(|&i| i < n));
    }
});

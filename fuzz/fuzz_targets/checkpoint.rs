//! The checkpoint reader on any bytes; a film it accepts has finite
//! pixels.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok((film, _)) = illum::film::decode_checkpoint(data.to_vec()) {
        assert!(film.pixels().iter().all(|p| p.is_finite()));
    }
});

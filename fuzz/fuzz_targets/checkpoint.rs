//! The checkpoint reader on any bytes, for a render of 24 × 16 pixels (the
//! size of the seeds that scripts/fuzz.sh writes); a film it accepts has
//! finite pixels.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok((film, _)) = illum::film::decode_checkpoint(data.to_vec(), (24, 16)) {
        assert!(film.pixels().iter().all(|p| p.is_finite()));
    }
});

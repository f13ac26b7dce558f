//! The PFM reader on any bytes; an image it accepts has width × height
//! pixels.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(image) = illum::film::decode_pfm(data) {
        assert_eq!(image.pixels.len(), image.width * image.height);
    }
});

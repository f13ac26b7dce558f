//! The OpenEXR reader (through the film's reader) on any bytes; an image it
//! accepts has width × height pixels.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(image) = illum::film::decode_exr(data) {
        assert_eq!(image.pixels.len(), image.width * image.height);
    }
});

//! FNV-1a, 64 bits (Fowler, Noll and Vo): a fast, stable hash of bytes,
//! for fingerprints of scenes and checksums of files (not for security).
//! h₀ = 0xcbf29ce484222325; for each byte b: h = (h ⊕ b) · 0x100000001b3.

/// A running FNV-1a hash; bytes come in by [`Fnv1a::bytes`] or as text
/// through `std::fmt::Write` (so `write!` hashes a value's formatting).
pub struct Fnv1a(pub u64);

impl Default for Fnv1a {
    fn default() -> Self {
        Self(0xCBF2_9CE4_8422_2325)
    }
}

impl Fnv1a {
    pub fn bytes(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 ^ b as u64).wrapping_mul(0x0000_0100_0000_01B3);
        }
    }
}

impl std::fmt::Write for Fnv1a {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        self.bytes(s.as_bytes());
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_published_test_vectors() {
        // From the FNV reference (Noll): "" and "a", "foobar".
        for (text, want) in [
            ("", 0xcbf29ce484222325u64),
            ("a", 0xaf63dc4c8601ec8c),
            ("foobar", 0x85944171f73967e8),
        ] {
            let mut h = Fnv1a::default();
            h.bytes(text.as_bytes());
            assert_eq!(h.0, want, "{text:?}");
        }
    }
}

//! Random numbers as pure functions of (pixel, sample, dimension, seed).
//!
//! A renderer never carries generator state between pixels: the u-th number
//! of sample s of pixel p is `hash(p, s, u, seed)`. The image therefore does
//! not depend on how pixels are split into tiles or threads, and any sample
//! can be recomputed on its own (for resuming, or splitting one image across
//! machines).
//!
//! The two pixel-position dimensions are stratified with correlated
//! multi-jittered sampling (Kensler, "Correlated Multi-Jittered Sampling",
//! Pixar 2013): the N = m·n samples of a pixel fall one into each cell of an
//! m × n grid, and one into each of N columns and each of N rows.

use glam::Vec2;

/// The splitmix64 finalizer: a bijective 64-bit mix with full avalanche.
#[inline]
fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A 64-bit hash of four words.
#[inline]
pub fn hash4(a: u64, b: u64, c: u64, d: u64) -> u64 {
    let mut h = mix64(d ^ 0x243F_6A88_85A3_08D3);
    h = mix64(h ^ c);
    h = mix64(h ^ b);
    mix64(h ^ a)
}

/// A uniform number in [0, 1) from the top 24 bits of a hash (exactly
/// representable as f32, never 1).
#[inline]
pub fn hash_to_unit(pixel: u64, sample: u64, dimension: u64, seed: u64) -> f32 {
    (hash4(pixel, sample, dimension, seed) >> 40) as f32 * (1.0 / (1u64 << 24) as f32)
}

/// The low 24 bits as a uniform number in [0, 1) (exactly representable
/// as f32, never 1).
#[inline]
fn unit(bits: u64) -> f32 {
    (bits & 0xFF_FFFF) as f32 * (1.0 / (1u64 << 24) as f32)
}

/// A pseudo-random permutation of [0, len): element `i` under pattern `p`.
/// A bijective hash on the smallest power-of-two domain that covers `len`,
/// applied until the value falls inside [0, len) ("cycle walking").
pub fn permute(i: u32, len: u32, p: u32) -> u32 {
    if len <= 1 {
        return 0;
    }
    let mask = u32::MAX >> (len - 1).leading_zeros();
    let mut x = i;
    loop {
        // Each step is a bijection on [0, mask]: xor with a constant,
        // multiplication by an odd number mod 2^k, xor-shift right, addition.
        x ^= p & mask;
        x = x.wrapping_mul(0x9E37_79B1) & mask;
        x ^= x >> 3;
        x = x.wrapping_add(p >> 7) & mask;
        x = x.wrapping_mul(0x85EB_CA77 | 1) & mask;
        x ^= x >> 5;
        x ^= (p >> 17) & mask;
        x = x.wrapping_mul(0xC2B2_AE3D) & mask;
        x ^= x >> 7;
        if x < len {
            return x;
        }
    }
}

/// The N = m·n samples of a pixel (or of one light at one point) and the
/// m × n grid they are stratified in: m the largest divisor of N not above
/// √N. Made once per render (or per light sample of n points) rather than
/// once per sample: finding m takes a square root and divisions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Strata {
    count: u32,
    m: u32,
    n: u32,
}

impl Strata {
    pub fn new(count: u32) -> Self {
        let mut m = (count as f64).sqrt() as u32;
        while m > 1 && !count.is_multiple_of(m) {
            m -= 1;
        }
        let m = m.max(1);
        Self {
            count,
            m,
            n: count / m,
        }
    }
}

/// Sample `s` of the correlated multi-jittered points of `strata` in
/// [0, 1)² for pattern `p` (one pattern per pixel).
#[inline]
pub fn multi_jitter(s: u32, strata: Strata, p: u32) -> Vec2 {
    let Strata { count, m, n } = strata;
    let s = permute(s, count, p.wrapping_mul(0x51ED_270B));
    let (col, row) = (s % m, s / m);
    let sx = permute(col, m, p.wrapping_mul(0xA511_E9B3));
    let sy = permute(row, n, p.wrapping_mul(0x63D8_3595));
    let h = hash4(s as u64, p as u64, 0x6A09_E667, 0);
    let jx = (h >> 40) as f32 * (1.0 / (1u64 << 24) as f32);
    let jy = ((h >> 16) & 0xFF_FFFF) as f32 * (1.0 / (1u64 << 24) as f32);
    let x = (col as f32 + (sy as f32 + jx) / n as f32) / m as f32;
    let y = (row as f32 + (sx as f32 + jy) / m as f32) / n as f32;
    // Rounding can reach 1.0 for the last stratum of large counts.
    Vec2::new(x.min(ONE_MINUS_EPSILON), y.min(ONE_MINUS_EPSILON))
}

/// The largest f32 below 1.
pub const ONE_MINUS_EPSILON: f32 = 1.0 - f32::EPSILON / 2.0;

/// The first two dimensions of the Sobol sequence, a (0, 2)-sequence in
/// base 2, as 32-bit fractions with their bits reversed (the order the
/// Owen scramble works in): dimension 0 is the van der Corput radical
/// inverse, so reversed it is i itself; dimension 1 has the generator
/// matrix of Sobol's second dimension (all direction numbers m_k = 1), whose
/// columns reversed are r_0 = 1, r_(k+1) = r_k ⊕ (r_k ≪ 1). `bits` is how
/// many low bits of i may be set (a fixed count, so that the loop's exit is
/// predictable). Each block of 2^m consecutive points is a (0, m, 2)-net:
/// every elementary interval of area 2^−m holds exactly one point.
pub fn sobol_2d_reversed(i: u32, bits: u32) -> (u32, u32) {
    let (mut y, mut r) = (0u32, 1u32);
    for k in 0..bits {
        y ^= r & ((i >> k) & 1).wrapping_neg();
        r ^= r << 1;
    }
    (i, y)
}

/// A nested uniform (Owen) scramble of a 32-bit fraction given with its
/// bits reversed, by hashing: each bit is flipped depending on the bits
/// above it and the seed (the Laine–Karras construction in reversed bit
/// order, as in pbrt-v4), so the net structure survives and the points
/// become randomized. Returns the scrambled fraction in normal bit order.
pub fn owen_scramble(reversed: u32, seed: u32) -> u32 {
    let mut v = reversed;
    v ^= v.wrapping_mul(0x3d20_adea);
    v = v.wrapping_add(seed);
    v = v.wrapping_mul((seed >> 16) | 1);
    v ^= v.wrapping_mul(0x0552_6c56);
    v ^= v.wrapping_mul(0x53a2_2864);
    v.reverse_bits()
}

/// A 32-bit fraction as an f32 in [0, 1) (its top 24 bits).
fn fraction(v: u32) -> f32 {
    (v >> 8) as f32 * (1.0 / (1u32 << 24) as f32)
}

/// Where the numbers after the pixel position come from.
#[derive(
    Clone,
    Copy,
    Debug,
    Default,
    PartialEq,
    Eq,
    strum::EnumString,
    strum::VariantNames,
    strum::IntoStaticStr,
)]
#[strum(serialize_all = "kebab-case")]
pub enum SamplerKind {
    /// Independent uniform numbers, hashed from (pixel, sample, dimension, seed).
    #[default]
    Independent,
    /// Owen-scrambled Sobol points, two dimensions at a time, the pixel's
    /// samples shuffled differently for each pair of dimensions (pbrt-v4's
    /// padded Sobol sampler): stratified in every pair for a power-of-two
    /// sample count.
    Sobol,
}

/// The random numbers of one camera sample: sample `sample` of `count` in
/// pixel `pixel`. Dimensions 0 and 1 are the stratified position inside
/// the pixel; every later dimension is an independent uniform number, or
/// with [`SamplerKind::Sobol`] a scrambled Sobol coordinate.
///
/// The key (pixel, sample, seed) is hashed once, when the sampler is made;
/// dimension k is then one mix of key + k·φ (φ = 2⁶⁴ / golden ratio), the
/// splitmix64 sequence started at the key: a pure function of (pixel,
/// sample, dimension, seed) that costs one 64-bit mix per number.
#[derive(Clone, Debug)]
pub struct PixelSampler {
    /// The hash of (pixel, sample, seed): the independent numbers' stream.
    stream: u64,
    /// The hash of (pixel, seed): the pixel's patterns (its stratification
    /// of the pixel area and its Sobol scrambles), shared by its samples.
    pattern: u64,
    sample: u32,
    strata: Strata,
    dimension: u64,
    kind: SamplerKind,
}

/// 2⁶⁴ / φ, the splitmix64 increment.
const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;

impl PixelSampler {
    pub fn new(seed: u64, pixel: u64, sample: u32, count: u32) -> Self {
        Self::in_strata(seed, pixel, sample, Strata::new(count))
    }

    /// [`PixelSampler::new`] with the pixel's strata made beforehand.
    #[inline]
    pub fn in_strata(seed: u64, pixel: u64, sample: u32, strata: Strata) -> Self {
        Self {
            stream: hash4(pixel, sample as u64, 0x5EED_57EA, seed),
            pattern: hash4(pixel, 0, 0x9A77_E64E, seed),
            sample,
            strata,
            dimension: 2,
            kind: SamplerKind::Independent,
        }
    }

    /// The same sampler drawing its numbers the way `kind` says.
    pub fn with_kind(self, kind: SamplerKind) -> Self {
        Self { kind, ..self }
    }

    /// 64 random bits for the current dimension, which is then used up.
    #[inline]
    fn next_bits(&mut self) -> u64 {
        let h = mix64(
            self.stream
                .wrapping_add(self.dimension.wrapping_mul(GOLDEN)),
        );
        self.dimension += 1;
        h
    }

    /// The Sobol point for the pair of dimensions starting at the current one.
    fn sobol_pair(&mut self) -> Vec2 {
        let h = mix64(self.pattern ^ self.dimension.wrapping_mul(GOLDEN));
        self.dimension += 2;
        let count = self.strata.count;
        let index = permute(self.sample, count, h as u32);
        let bits = u32::BITS - count.saturating_sub(1).leading_zeros();
        let (x, y) = sobol_2d_reversed(index, bits);
        Vec2::new(
            fraction(owen_scramble(x, (h >> 32) as u32)),
            fraction(owen_scramble(y, (h >> 16) as u32 ^ 0x9E37_79B9)),
        )
    }

    /// The position inside the pixel, in [0, 1)².
    pub fn pixel_offset(&self) -> Vec2 {
        multi_jitter(self.sample, self.strata, self.pattern as u32)
    }

    /// The next uniform number in [0, 1).
    pub fn next_1d(&mut self) -> f32 {
        if self.kind == SamplerKind::Sobol {
            return self.sobol_pair().x;
        }
        unit(self.next_bits() >> 40)
    }

    /// The next two uniform numbers, from one dimension's 64 bits (two
    /// disjoint 24-bit fields).
    pub fn next_2d(&mut self) -> Vec2 {
        if self.kind == SamplerKind::Sobol {
            return self.sobol_pair();
        }
        let h = self.next_bits();
        Vec2::new(unit(h >> 40), unit(h >> 16))
    }

    /// `n` stratified points in [0, 1)², multi-jittered with a fresh
    /// pattern on each call: the n samples of one light at one point.
    pub fn stratified_2d(&mut self, n: u32) -> impl Iterator<Item = Vec2> + use<> {
        let h = self.next_bits();
        let sobol = (n == 1 && self.kind == SamplerKind::Sobol).then(|| self.sobol_pair());
        let strata = Strata::new(n);
        (0..n).map(move |k| {
            if let Some(p) = sobol {
                p
            } else if n == 1 {
                // One point: two independent numbers from the hash's bits.
                Vec2::new(unit(h >> 40), unit(h >> 16))
            } else {
                multi_jitter(k, strata, h as u32)
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn permute_is_a_permutation() {
        for len in [1u32, 2, 3, 7, 16, 100, 1000] {
            for p in [0u32, 1, 0xDEAD_BEEF] {
                let mut seen = vec![false; len as usize];
                for i in 0..len {
                    let j = permute(i, len, p) as usize;
                    assert!(!seen[j], "len {len}: {j} twice");
                    seen[j] = true;
                }
            }
        }
    }

    #[test]
    fn multi_jitter_is_stratified_in_cells_rows_and_columns() {
        for count in [1u32, 4, 6, 7, 16, 64, 100] {
            let strata = Strata::new(count);
            let (m, n) = (strata.m, strata.n);
            assert_eq!(m * n, count);
            let pts: Vec<Vec2> = (0..count).map(|s| multi_jitter(s, strata, 12345)).collect();
            let mut cells = vec![0; count as usize];
            let mut cols = vec![0; count as usize];
            let mut rows = vec![0; count as usize];
            for p in &pts {
                assert!((0.0..1.0).contains(&p.x) && (0.0..1.0).contains(&p.y));
                let (cx, cy) = ((p.x * m as f32) as u32, (p.y * n as f32) as u32);
                cells[(cy * m + cx) as usize] += 1;
                cols[(p.x * count as f32) as usize] += 1;
                rows[(p.y * count as f32) as usize] += 1;
            }
            assert!(
                cells.iter().all(|&c| c == 1),
                "count {count}: cells {cells:?}"
            );
            assert!(cols.iter().all(|&c| c == 1), "count {count}: columns");
            assert!(rows.iter().all(|&c| c == 1), "count {count}: rows");
        }
    }

    #[test]
    fn sobol_blocks_are_0_m_2_nets_before_and_after_scrambling() {
        // Every elementary interval [a/2^i, (a+1)/2^i) × [b/2^j, (b+1)/2^j)
        // with i + j = m holds exactly one of the points 0 .. 2^m − 1.
        let m = 6;
        for seed in [None, Some(7u32), Some(0xDEAD_BEEF)] {
            let pts: Vec<(u32, u32)> = (0..1u32 << m)
                .map(|i| {
                    let (x, y) = sobol_2d_reversed(i, m);
                    match seed {
                        None => (x.reverse_bits(), y.reverse_bits()),
                        Some(s) => (owen_scramble(x, s), owen_scramble(y, s ^ 0x1234_5678)),
                    }
                })
                .collect();
            for i in 0..=m {
                let j = m - i;
                let mut count = vec![0u32; 1 << m];
                for &(x, y) in &pts {
                    let (a, b) = (
                        x.checked_shr(32 - i).unwrap_or(0),
                        y.checked_shr(32 - j).unwrap_or(0),
                    );
                    count[((a << j) | b) as usize] += 1;
                }
                assert!(count.iter().all(|&c| c == 1), "seed {seed:?}, {i}×{j}");
            }
        }
    }

    #[test]
    fn sobol_samples_integrate_a_smooth_function_with_less_error() {
        // ∫∫ x y e^(x+y) dx dy over [0,1]² = 1: the mean squared error of
        // 64-sample estimates over many pixels, independent against Sobol.
        let f = |p: Vec2| p.x * p.y * (p.x + p.y).exp();
        let mse = |kind: SamplerKind| {
            let mut sum = 0.0f64;
            for pixel in 0..200u64 {
                let est: f64 = (0..64)
                    .map(|s| {
                        let mut sampler = PixelSampler::new(1, pixel, s, 64).with_kind(kind);
                        f(sampler.next_2d()) as f64
                    })
                    .sum::<f64>()
                    / 64.0;
                sum += (est - 1.0).powi(2);
            }
            sum / 200.0
        };
        let (independent, sobol) = (mse(SamplerKind::Independent), mse(SamplerKind::Sobol));
        assert!(sobol < 0.1 * independent, "{sobol} vs {independent}");
    }

    #[test]
    fn uniform_numbers_have_the_moments_of_the_uniform_distribution() {
        // Mean 1/2 and variance 1/12, within 4 standard errors.
        let n = 100_000;
        let xs: Vec<f64> = (0..n).map(|i| hash_to_unit(i, 3, 5, 42) as f64).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!((mean - 0.5).abs() < 4.0 * (1.0f64 / 12.0 / n as f64).sqrt());
        assert!((var - 1.0 / 12.0).abs() < 4.0 * (1.0f64 / 180.0 / n as f64).sqrt());
    }

    #[test]
    fn a_samples_dimensions_are_jointly_uniform() {
        // The numbers drawn one after the other (next_1d, the two halves of
        // next_2d, next_1d), over 25,600 samples of 256 pixels: each pair of
        // neighbours fills an 8 × 8 grid evenly. χ² with 63 degrees of
        // freedom has mean 63 and standard deviation √126 ≈ 11.2; 120 lies
        // five of them above.
        let draws: Vec<[f32; 4]> = (0..256u64)
            .flat_map(|pixel| {
                (0..100u32).map(move |s| {
                    let mut sampler = PixelSampler::new(7, pixel, s, 100);
                    let a = sampler.next_1d();
                    let b = sampler.next_2d();
                    [a, b.x, b.y, sampler.next_1d()]
                })
            })
            .collect();
        for k in 0..3 {
            let mut cells = [0u32; 64];
            for d in &draws {
                let (x, y) = ((d[k] * 8.0) as usize, (d[k + 1] * 8.0) as usize);
                cells[y * 8 + x] += 1;
            }
            let expected = draws.len() as f64 / 64.0;
            let chi2: f64 = cells
                .iter()
                .map(|&c| (c as f64 - expected).powi(2) / expected)
                .sum();
            assert!(chi2 < 120.0, "dimensions {k}, {}: χ² = {chi2}", k + 1);
        }
    }
}

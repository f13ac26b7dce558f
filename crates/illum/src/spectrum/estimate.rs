//! The colour of one camera sample in spectral mode. The sample carries a
//! spectral quantity L (radiance, say) at the N wavelengths λ_k of a
//! [`SampledWavelengths`], each drawn with density p(λ_k); the Monte Carlo
//! estimate of its tristimulus values is
//!
//! X = (1/N) Σ_k L(λ_k) x̄(λ_k) / p(λ_k) / ∫ȳ dλ  (Y with ȳ, Z with z̄).
//!
//! Each λ_k on its own has density p, so each term's expectation is
//! ∫ L x̄ dλ / ∫ȳ dλ, the normalization of [`cie`] (L = 1 has Y = 1); the
//! hero rotation makes the N terms stratified rather than independent, which
//! lowers the variance without changing the mean. x̄, ȳ, z̄ are the 1 nm table
//! interpolated linearly ([`cie::xyz`]), and ∫ȳ dλ is the exact integral of
//! that interpolant over 360–830 nm, the trapezoidal sum 106.856915 (the
//! column sum 106.856917 less half the two end rows), so that L = 1 has
//! E\[Y\] = 1 exactly. Linear sRGB follows by [`Xyz::to_linear_srgb`].
//!
//! Nothing is clamped: the colour of a few wavelengths is often outside the
//! sRGB gamut (a negative component), and only the average of many samples
//! converges to the colour of L, so a clamp per sample would bias it. The
//! expectation is the integral that [`Sampled::to_xyz`](super::Sampled::to_xyz)
//! approximates deterministically with the 5 nm table (Mitsuba 3's
//! quadrature); the two tables' integrals differ slightly (for copper's η by
//! up to 6·10⁻⁴ in a linear sRGB component).

use std::sync::OnceLock;

use super::Rgb;
use super::cie::{self, Xyz};
use super::wavelengths::{N_WAVELENGTHS, SampledWavelengths};

/// ∫ȳ dλ over 360–830 nm of the linearly interpolated 1 nm table.
fn y_integral() -> f64 {
    static INTEGRAL: OnceLock<f64> = OnceLock::new();
    *INTEGRAL.get_or_init(|| {
        cie::table()
            .windows(2)
            .map(|w| 0.5 * (w[0].y + w[1].y))
            .sum()
    })
}

/// The estimate of CIE XYZ (Y = 1 for L = 1) from the values L(λ_k) at the
/// sampled wavelengths.
pub fn to_xyz(values: [f64; N_WAVELENGTHS], wavelengths: &SampledWavelengths) -> Xyz {
    let scale = 1.0 / (N_WAVELENGTHS as f64 * y_integral());
    let (lambda, pdf) = (wavelengths.lambda(), wavelengths.pdf());
    (0..N_WAVELENGTHS).fold(Xyz::default(), |sum, k| {
        let w = values[k] / pdf[k] * scale;
        let cmf = cie::xyz(lambda[k]);
        Xyz::new(sum.x + w * cmf.x, sum.y + w * cmf.y, sum.z + w * cmf.z)
    })
}

/// The estimate of linear sRGB from the values L(λ_k), not clamped.
pub fn to_rgb(values: [f64; N_WAVELENGTHS], wavelengths: &SampledWavelengths) -> Rgb {
    let [r, g, b] = to_xyz(values, wavelengths).to_linear_srgb();
    Rgb::new(r as f32, g as f32, b as f32)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::ior::conductor;
    use crate::test_support::Rng;

    type Sampler = fn(f64) -> SampledWavelengths;
    const SAMPLERS: [(&str, Sampler); 2] = [
        ("uniform", SampledWavelengths::uniform),
        ("visible", SampledWavelengths::visible),
    ];
    const SAMPLES: usize = 400_000;

    /// Per-sample estimates of the spectrum `s` with independent u.
    fn estimates(sampler: Sampler, s: impl Fn(f64) -> f64, seed: u64) -> Vec<Xyz> {
        let mut rng = Rng::new(seed);
        (0..SAMPLES)
            .map(|_| {
                let wavelengths = sampler(f64::from(rng.f32()));
                to_xyz(wavelengths.lambda().map(&s), &wavelengths)
            })
            .collect()
    }

    /// The mean of `values` and its standard error.
    fn mean_and_error(values: impl Iterator<Item = f64> + Clone) -> (f64, f64) {
        let n = values.clone().count() as f64;
        let mean = values.clone().sum::<f64>() / n;
        let var = values.map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
        (mean, (var / n).sqrt())
    }

    #[test]
    fn normalization_is_the_integral_of_the_interpolated_table() {
        // The data file's column sum of ȳ, 106.856917101172, less half its
        // end rows ȳ(360) = 3.917e-6 and ȳ(830) = 4.5181e-7.
        let want = 106.856_917_101_172 - 0.5 * (3.917e-6 + 4.5181e-7);
        assert!((y_integral() - want).abs() < 1e-9, "{}", y_integral());
    }

    #[test]
    fn one_sample_weights_each_wavelength_by_its_density() {
        // u = 0, uniform: λ = 360, 516.667, 673.333 nm, p = 1/470. From the
        // CIE table, interpolated by hand: ȳ(360) = 3.917e-6,
        // ȳ(516⅔) = 0.6293456 + ⅔ (0.6503068 − 0.6293456) = 0.6433197,
        // ȳ(673⅓) = 0.02632936 − ⅓ (0.02632936 − 0.02470805) = 0.02578892.
        let wavelengths = SampledWavelengths::uniform(0.0);
        let y_bar = 3.917e-6 + 0.643_319_73 + 0.025_788_92;
        let integral = 106.856_917_101_172 - 0.5 * (3.917e-6 + 4.5181e-7);
        let want = 470.0 / 3.0 * y_bar / integral;
        let xyz = to_xyz([1.0; N_WAVELENGTHS], &wavelengths);
        assert!((xyz.y - want).abs() < 1e-8, "{} vs {want}", xyz.y);
        // Linear in the values; one wavelength alone carries its own share:
        // x̄(516⅔) = 0.03901839, z̄(516⅔) = 0.09907992.
        let only_green = to_xyz([0.0, 2.0, 0.0], &wavelengths);
        let share = 2.0 * 470.0 / 3.0 / integral;
        assert!((only_green.y - share * 0.643_319_73).abs() < 1e-8);
        assert!((only_green.x - share * 0.039_018_39).abs() < 1e-8);
        assert!((only_green.z - share * 0.099_079_92).abs() < 1e-8);
    }

    #[test]
    fn constant_spectrum_converges_to_illuminant_e() {
        for (seed, (name, sampler)) in SAMPLERS.into_iter().enumerate() {
            let xyz = estimates(sampler, |_| 1.0, seed as u64);
            let (y, y_err) = mean_and_error(xyz.iter().map(|c| c.y));
            assert!((y - 1.0).abs() < 4.0 * y_err, "{name}: Y = {y} ± {y_err}");
            // The chromaticity is a ratio of means, x = X̄ / S̄ with
            // S = X + Y + Z; its standard error (delta method) is that of
            // (X − x S) / S̄.
            let s = |c: &Xyz| c.x + c.y + c.z;
            let s_mean = xyz.iter().map(s).sum::<f64>() / SAMPLES as f64;
            for (axis, i) in [("x", 0), ("y", 1)] {
                let part = |c: &Xyz| [c.x, c.y][i];
                let ratio = xyz.iter().map(part).sum::<f64>() / SAMPLES as f64 / s_mean;
                let linearized = xyz.iter().map(|c| (part(c) - ratio * s(c)) / s_mean);
                let (_, err) = mean_and_error(linearized);
                // Illuminant E is (1/3, 1/3); the 1 nm table's own sums put it
                // at (0.33331, 0.33329), within 5e-5.
                assert!(
                    (ratio - 1.0 / 3.0).abs() < 4.0 * err + 5e-5,
                    "{name}: {axis} = {ratio} ± {err}"
                );
                assert!(err < 1e-3, "{name}: {axis} error {err}");
            }
        }
    }

    #[test]
    fn copper_index_converges_to_its_integrated_rgb() {
        // The reference is Sampled::to_rgb: Mitsuba 3's deterministic
        // quadrature over the 5 nm table, independent of this estimator.
        // Its clamp to 0 is inactive (copper's η reduces to positive RGB).
        // The two tables' integrals of copper's η differ by 5.7e-4 in red,
        // 2.8e-4 in green and 3e-6 in blue (a 0.05 nm quadrature of the 1 nm
        // table against Mitsuba's); 1e-3 covers that.
        let cu = conductor("Cu").unwrap();
        let want = cu.eta_spectrum.to_rgb().to_array().map(f64::from);
        let unclamped = cu.eta_spectrum.to_xyz().to_linear_srgb();
        assert!(unclamped.iter().all(|&c| c > 0.0), "{unclamped:?}");
        let eta = |lambda: f64| cu.eta_spectrum.eval(lambda).unwrap_or(0.0);
        for (seed, (name, sampler)) in SAMPLERS.into_iter().enumerate() {
            let mut rng = Rng::new(100 + seed as u64);
            let rgb: Vec<[f64; 3]> = (0..SAMPLES)
                .map(|_| {
                    let wavelengths = sampler(f64::from(rng.f32()));
                    let rgb = to_rgb(wavelengths.lambda().map(eta), &wavelengths);
                    rgb.to_array().map(f64::from)
                })
                .collect();
            for c in 0..3 {
                let (mean, err) = mean_and_error(rgb.iter().map(|v| v[c]));
                assert!(
                    (mean - want[c]).abs() < 4.0 * err + 1e-3,
                    "{name} channel {c}: {mean} ± {err} vs {}",
                    want[c]
                );
                assert!(err < 3e-3, "{name} channel {c}: error {err}");
            }
        }
    }

    #[test]
    fn out_of_gamut_samples_keep_negative_components() {
        // 520 nm alone is outside the sRGB gamut: red is negative.
        let wavelengths = SampledWavelengths::uniform((520.0 - 360.0) / 470.0);
        assert!((wavelengths.lambda()[0] - 520.0).abs() < 1e-9);
        let rgb = to_rgb([1.0, 0.0, 0.0], &wavelengths);
        assert!(rgb.r < 0.0 && rgb.g > 0.0, "{rgb:?}");
    }
}

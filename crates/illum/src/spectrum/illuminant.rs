//! Emission spectra from RGB: the CIE standard illuminant D65 (the white of
//! sRGB) and the uplift of an emitted RGB colour to a spectrum.
//!
//! D65 is tabulated from 300 to 780 nm in 5 nm steps (CIE 015:2018), read
//! linearly between rows and held at its end values beyond. [`d65`] is
//! normalized so that its luminance is 1: ∫ D65(λ) ȳ(λ) dλ = ∫ ȳ(λ) dλ
//! over the CIE table's 1 nm grid, so a light of RGB (1, 1, 1) has
//! XYZ = (0.9505, 1, 1.089) and linear sRGB (1, 1, 1).
//!
//! An emitted colour c with largest channel s > 0 becomes
//! S(λ) = s · R_{c/s}(λ) · D65(λ), R the reflectance uplift of Smits
//! ([`super::uplift`]): white light is D65, and coloured light is D65
//! filtered by the reflectance that has c/s as its colour. Smits' bases were
//! fitted for an equal-energy white, so under D65 a saturated colour comes
//! back within about 4% of its largest channel (greys exactly).

use std::sync::OnceLock;

use super::Rgb;
use super::cie;
use super::uplift::Reflectance;

const TABLE: &str = include_str!("../../data/cie_d65.csv");

/// (first wavelength, step, relative powers) of the table, and the factor
/// that normalizes its luminance to 1.
struct D65 {
    first: f64,
    step: f64,
    values: Vec<f64>,
    scale: f64,
}

fn table() -> &'static D65 {
    static D: OnceLock<D65> = OnceLock::new();
    D.get_or_init(|| {
        let rows: Vec<(f64, f64)> = TABLE
            .lines()
            .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
            .map(|l| {
                let (w, v) = l.split_once(',').expect("built-in D65 table: two columns");
                (
                    w.trim().parse().expect("built-in D65 table: wavelength"),
                    v.trim().parse().expect("built-in D65 table: value"),
                )
            })
            .collect();
        let mut d = D65 {
            first: rows[0].0,
            step: rows[1].0 - rows[0].0,
            values: rows.iter().map(|r| r.1).collect(),
            scale: 1.0,
        };
        // Luminance of the raw table relative to that of a flat spectrum 1.
        let (mut y, mut flat) = (0.0, 0.0);
        for (i, xyz) in cie::table().iter().enumerate() {
            let lambda = cie::LAMBDA_MIN + i as f64;
            y += raw(&d, lambda) * xyz.y;
            flat += xyz.y;
        }
        d.scale = flat / y;
        d
    })
}

fn raw(d: &D65, lambda: f64) -> f64 {
    let x = ((lambda - d.first) / d.step).clamp(0.0, (d.values.len() - 1) as f64);
    let i = (x as usize).min(d.values.len() - 2);
    let f = x - i as f64;
    d.values[i] * (1.0 - f) + d.values[i + 1] * f
}

/// The relative spectral power of D65 at λ \[nm\], with luminance 1.
pub fn d65(lambda: f64) -> f64 {
    let d = table();
    raw(d, lambda) * d.scale
}

/// The spectrum of an emitted RGB colour (radiance or intensity units
/// carry over): S(λ) = s · R_{c/s}(λ) · D65(λ).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Illuminant {
    scale: f64,
    tint: Reflectance,
}

impl Illuminant {
    pub fn from_rgb(c: Rgb) -> Self {
        let s = c.max_component().max(0.0) as f64;
        let tint = if s > 0.0 {
            Reflectance::from_rgb(c / s as f32)
        } else {
            Reflectance::from_rgb(Rgb::BLACK)
        };
        Self { scale: s, tint }
    }

    pub fn eval(&self, lambda: f64) -> f64 {
        self.scale * self.tint.eval(lambda) * d65(lambda)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::Sampled;

    fn integrate(f: impl Fn(f64) -> f64) -> [f64; 3] {
        let wl: Vec<f64> = (0..=4700).map(|i| 360.0 + i as f64 * 0.1).collect();
        let values = wl.iter().map(|&l| f(l)).collect();
        Sampled::new(wl, values).unwrap().to_xyz().to_linear_srgb()
    }

    #[test]
    fn d65_is_the_white_of_srgb() {
        // Published: D65's relative power is 100 at 560 nm and 117.812 at 460 nm.
        assert!((d65(460.0) / d65(560.0) - 1.178_12).abs() < 1e-5);
        let rgb = integrate(d65);
        for c in rgb {
            assert!((c - 1.0).abs() < 2e-3, "{rgb:?}");
        }
    }

    #[test]
    fn an_emitted_colour_keeps_its_rgb() {
        // Smits fitted his bases for an equal-energy white; seen under D65
        // a saturated colour comes back within 4% of its largest channel
        // (red (1, 0.2, 0.05): 1.038, 0.200, 0.054), greys and the Cornell
        // light (17, 12, 4) within 1%.
        for c in [
            Rgb::new(17.0, 12.0, 4.0),
            Rgb::new(1.0, 0.2, 0.05),
            Rgb::gray(3.0),
        ] {
            let rgb = integrate(|l| Illuminant::from_rgb(c).eval(l));
            let s = c.max_component() as f64;
            for (got, want) in rgb.iter().zip(c.to_array()) {
                assert!((got - want as f64).abs() < 0.05 * s, "{c:?}: {rgb:?}");
            }
        }
        assert_eq!(Illuminant::from_rgb(Rgb::BLACK).eval(500.0), 0.0);
    }
}

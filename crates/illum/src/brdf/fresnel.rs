//! Fresnel reflectance: the fraction of light a smooth interface reflects,
//! depending on the angle of incidence α and (through the index of
//! refraction) on the wavelength λ: the course's r_s(λ, α).
//!
//! - Schlick (1994): F = F₀ + (1 − F₀)(1 − cos α)⁵, F₀ the reflectance at
//!   normal incidence.
//! - Dielectric with relative index η = n_t / n_i (exact, unpolarized):
//!   R_s = ((cos α − η cos β) / (cos α + η cos β))²,
//!   R_p = ((η cos α − cos β) / (η cos α + cos β))², F = (R_s + R_p) / 2,
//!   with Snell's law sin β = sin α / η; total internal reflection (F = 1)
//!   where sin α / η ≥ 1.
//! - Conductor with complex index η + iκ (exact, unpolarized): the same
//!   formulas in complex arithmetic, F = (|r_s|² + |r_p|²) / 2; at normal
//!   incidence F = ((η − 1)² + κ²) / ((η + 1)² + κ²).
//!
//! `cos_i` is the cosine of the angle between the incident direction and
//! the (micro)surface normal, both on the same side (cos_i ≥ 0 outside).

use crate::params::{Default, Interval, Kind, Param, ParamError, Values};
use crate::spectrum::Spectrum;
use crate::spectrum::ior::{self, Conductor};

/// The Fresnel keys a model with a Fresnel term takes, at most one of them
/// given (`eta` with `k`); `default` says what F is when none is.
pub const fn params(default: &'static str) -> [Param; 5] {
    let d = Default::Otherwise(default);
    [
        Param {
            name: "conductor",
            kind: Kind::Choice(ior::CONDUCTORS),
            default: d,
            unit: "",
            meaning: "a measured metal: its tabulated η(λ), κ(λ) (reduced to RGB as Mitsuba 3 does)",
        },
        Param {
            name: "eta",
            kind: Kind::Colour(Interval::above(0.0)),
            default: d,
            unit: "",
            meaning: "η, the real part of a conductor's complex index η + iκ per channel (with `k`)",
        },
        Param {
            name: "k",
            kind: Kind::Colour(Interval::at_least(0.0)),
            default: d,
            unit: "",
            meaning: "κ, the extinction coefficient per channel (with `eta`)",
        },
        Param {
            name: "ior",
            kind: Kind::Number(Interval::open_closed(0.0, 10.0)),
            default: d,
            unit: "",
            meaning: "n, a dielectric's index of refraction: exact unpolarized Fresnel",
        },
        Param {
            name: "f0",
            kind: Kind::Colour(Interval::closed(0.0, 1.0)),
            default: d,
            unit: "",
            meaning: "F₀, the normal-incidence reflectance of Schlick's approximation",
        },
    ]
}

/// The Fresnel term of a material.
#[derive(Clone, Debug, PartialEq)]
pub enum Fresnel {
    /// Schlick's approximation with normal-incidence reflectance F₀.
    Schlick { f0: Spectrum },
    /// A dielectric of relative index of refraction η (e.g. 1.5 for glass).
    Dielectric { eta: f32 },
    /// A conductor with complex index η + iκ per channel.
    Conductor { eta: Spectrum, k: Spectrum },
    /// A measured metal: its RGB reduction in RGB mode, its tabulated
    /// η(λ), κ(λ) in spectral mode.
    Measured(&'static Conductor),
}

impl Fresnel {
    /// The term of the Fresnel keys of [`params`] in `v`, or `default`.
    pub fn from_params(v: &Values, default: Fresnel) -> Result<Self, ParamError> {
        const TERMS: [&str; 4] = ["conductor", "eta", "ior", "f0"];
        let given: Vec<&'static str> = TERMS.into_iter().filter(|k| v.has(k)).collect();
        if let [first, second, ..] = given[..] {
            return Err(ParamError::new(
                &[second],
                format!(
                    "give only one Fresnel term: conductor, eta (with k), ior or f0 (`{first}` is given too)"
                ),
            ));
        }
        let k = v.has("k");
        match given.first().copied() {
            None if k => Err(ParamError::new(
                &["k"],
                "k (the extinction coefficient) needs eta",
            )),
            None => Ok(default),
            Some("eta") if !k => Err(ParamError::new(
                &["eta"],
                "eta needs k, the extinction coefficient (k = 0 for a dielectric; or use ior)",
            )),
            Some("eta") => Ok(Fresnel::Conductor {
                eta: v.colour("eta")?,
                k: v.colour("k")?,
            }),
            Some(_) if k => Err(ParamError::new(
                &["k"],
                "k belongs with eta, not with conductor, ior or f0",
            )),
            Some("conductor") => {
                let name = v.choice_name("conductor").unwrap_or_default();
                ior::conductor(name)
                    .map(Fresnel::Measured)
                    .ok_or_else(|| ParamError::new(&["conductor"], "unknown conductor"))
            }
            Some("ior") => Ok(Fresnel::Dielectric {
                eta: v.number("ior")?,
            }),
            Some(_) => Ok(Fresnel::Schlick {
                f0: v.colour("f0")?,
            }),
        }
    }

    /// F(cos α) per channel.
    pub fn eval(&self, cos_i: f32) -> Spectrum {
        match self {
            Fresnel::Schlick { f0 } => schlick(*f0, cos_i),
            Fresnel::Dielectric { eta } => Spectrum::gray(dielectric(cos_i, *eta)),
            Fresnel::Conductor { eta, k } => conductor_rgb(cos_i, *eta, *k),
            Fresnel::Measured(c) => conductor_rgb(cos_i, c.eta, c.k),
        }
    }
}

/// The conductor formula per channel.
fn conductor_rgb(cos_i: f32, eta: Spectrum, k: Spectrum) -> Spectrum {
    Spectrum::new(
        conductor(cos_i, eta.r, k.r),
        conductor(cos_i, eta.g, k.g),
        conductor(cos_i, eta.b, k.b),
    )
}

/// Schlick's approximation F₀ + (1 − F₀)(1 − cos α)⁵.
pub fn schlick(f0: Spectrum, cos_i: f32) -> Spectrum {
    let c = (1.0 - cos_i.clamp(0.0, 1.0)).powi(5);
    f0 + (Spectrum::WHITE - f0) * c
}

/// The s- and p-polarized reflectances (R_s, R_p) of a dielectric interface
/// of relative index η. Light arriving from inside (cos_i < 0) sees 1/η.
pub fn dielectric_polarized(cos_i: f32, eta: f32) -> (f32, f32) {
    let (cos_i, eta) = if cos_i < 0.0 {
        (-cos_i, 1.0 / eta)
    } else {
        (cos_i, eta)
    };
    let cos_i = cos_i.min(1.0);
    let sin2_t = (1.0 - cos_i * cos_i) / (eta * eta);
    if sin2_t >= 1.0 {
        return (1.0, 1.0);
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    let rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    let rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    (rs * rs, rp * rp)
}

/// The unpolarized reflectance (R_s + R_p) / 2 of a dielectric interface.
pub fn dielectric(cos_i: f32, eta: f32) -> f32 {
    let (rs, rp) = dielectric_polarized(cos_i, eta);
    0.5 * (rs + rp)
}

/// A complex number, for the conductor's index η + iκ.
#[derive(Clone, Copy, Debug)]
struct Complex {
    re: f64,
    im: f64,
}

impl Complex {
    fn new(re: f64, im: f64) -> Self {
        Self { re, im }
    }
    fn add(self, o: Self) -> Self {
        Self::new(self.re + o.re, self.im + o.im)
    }
    fn sub(self, o: Self) -> Self {
        Self::new(self.re - o.re, self.im - o.im)
    }
    fn mul(self, o: Self) -> Self {
        Self::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
    fn div(self, o: Self) -> Self {
        let d = o.re * o.re + o.im * o.im;
        Self::new(
            (self.re * o.re + self.im * o.im) / d,
            (self.im * o.re - self.re * o.im) / d,
        )
    }
    fn norm2(self) -> f64 {
        self.re * self.re + self.im * self.im
    }
    /// The principal square root (non-negative real part).
    fn sqrt(self) -> Self {
        let r = self.norm2().sqrt();
        let re = (0.5 * (r + self.re)).max(0.0).sqrt();
        let im = (0.5 * (r - self.re)).max(0.0).sqrt().copysign(self.im);
        Self::new(re, im)
    }
}

/// The unpolarized reflectance of a conductor of complex index η + iκ,
/// from Snell's law and the Fresnel equations in complex arithmetic (f64).
pub fn conductor(cos_i: f32, eta: f32, k: f32) -> f32 {
    let cos_i = cos_i.clamp(0.0, 1.0) as f64;
    let n = Complex::new(eta as f64, k as f64);
    let c = Complex::new(cos_i, 0.0);
    let sin2_i = Complex::new(1.0 - cos_i * cos_i, 0.0);
    let cos_t = Complex::new(1.0, 0.0).sub(sin2_i.div(n.mul(n))).sqrt();
    let r_s = c.sub(n.mul(cos_t)).div(c.add(n.mul(cos_t)));
    let r_p = n.mul(c).sub(cos_t).div(n.mul(c).add(cos_t));
    (0.5 * (r_s.norm2() + r_p.norm2())) as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_incidence_matches_the_closed_form() {
        for (n, k) in [(1.5f32, 0.0f32), (0.27, 3.41), (1.1, 2.5), (2.4, 0.0)] {
            let want = ((n - 1.0).powi(2) + k * k) / ((n + 1.0).powi(2) + k * k);
            assert!((conductor(1.0, n, k) - want).abs() < 1e-6, "{n} + {k}i");
        }
        // Glass, n = 1.5: ((1.5 − 1)/(1.5 + 1))² = 0.04.
        assert!((dielectric(1.0, 1.5) - 0.04).abs() < 1e-7);
        // A conductor with κ = 0 is a dielectric.
        for c in [0.1f32, 0.5, 0.9] {
            assert!((conductor(c, 1.5, 0.0) - dielectric(c, 1.5)).abs() < 1e-6);
        }
    }

    #[test]
    fn p_polarized_reflectance_vanishes_at_brewsters_angle() {
        // tan θ_B = η.
        for eta in [1.33f32, 1.5, 2.4] {
            let cos_b = eta.atan().cos();
            let (rs, rp) = dielectric_polarized(cos_b, eta);
            assert!(rp < 1e-10, "η = {eta}: R_p = {rp}");
            assert!(rs > 0.05);
        }
    }

    #[test]
    fn total_internal_reflection_beyond_the_critical_angle() {
        // From inside glass (cos_i < 0 seen from outside): critical angle asin(1/1.5) = 41.81°.
        let eta = 1.5f32;
        let critical = (1.0 / eta).asin();
        assert_eq!(dielectric(-(critical + 0.01).cos(), eta), 1.0);
        assert!(dielectric(-(critical - 0.01).cos(), eta) < 1.0);
        // Grazing incidence from outside reflects everything.
        assert!((dielectric(0.0, eta) - 1.0).abs() < 1e-6);
        assert!((conductor(0.0, 0.27, 3.41) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn schlick_is_exact_at_the_ends_and_close_for_glass() {
        let f0 = Spectrum::gray(0.04);
        assert_eq!(schlick(f0, 1.0), f0);
        assert_eq!(schlick(f0, 0.0), Spectrum::WHITE);
        // For glass, Schlick's absolute error is at most 0.0357 (at 85°,
        // from the exact formula evaluated on a 0.1° grid by hand).
        for i in 0..=90 {
            let c = (i as f32).to_radians().cos();
            assert!(
                (schlick(f0, c).r - dielectric(c, 1.5)).abs() < 0.036,
                "{i}°"
            );
        }
    }
}

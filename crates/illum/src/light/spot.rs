//! Spot light (the course's "Strahler"): a point light whose intensity
//! depends on the angle θ from its axis (Warn 1983), with a smooth edge:
//!
//! I(θ) = I cos^n θ · s(cos θ),  E = I(θ) / d²,
//!
//! s rising smoothly (smoothstep) from 0 at the outer cone angle to 1 at the
//! inner one. Power Φ = 2π I ∫₀^θ_outer cos^n θ s(cos θ) sin θ dθ, by
//! quadrature (for n = 0 and a hard edge, 2π I (1 − cos θ_outer)).
//!
//! Parameters: [`SPEC`].

use std::f32::consts::TAU;

use glam::{Vec2, Vec3};

use super::{Light, LightSample, towards};
use crate::lanes::{Lane, V3};
use crate::params::{Default, Interval, Kind, Param, ParamError, Spec, Values};
use crate::spectrum::Spectrum;

/// `type = "spot"`.
pub const SPEC: Spec = Spec {
    name: "spot",
    meaning: "the course's Strahler: I(θ) = I cosⁿθ (Warn), with a smooth edge between two cones",
    params: &[
        super::POSITION,
        Param {
            name: "direction",
            kind: Kind::Vector,
            default: Default::Otherwise("give look_at"),
            unit: "",
            meaning: "the axis, any non-zero length (or `look_at`, a point on it; one of the two)",
        },
        Param {
            name: "look_at",
            kind: Kind::Vector,
            default: Default::Otherwise("give direction"),
            unit: "m",
            meaning: "a point on the axis, not the position (or `direction`)",
        },
        Param {
            name: "intensity",
            kind: Kind::Colour(Interval::at_least(0.0)),
            default: Default::Required,
            unit: "W/sr",
            meaning: "I on the axis per channel",
        },
        Param {
            name: "exponent",
            kind: Kind::Number(Interval::closed(0.0, 1e4)),
            default: Default::Number(0.0),
            unit: "",
            meaning: "n, Warn's falloff exponent",
        },
        Param {
            name: "inner_angle",
            kind: Kind::Number(Interval::open(0.0, 90.0)),
            default: Default::Number(20.0),
            unit: "degrees",
            meaning: "full intensity inside this cone",
        },
        Param {
            name: "outer_angle",
            kind: Kind::Number(Interval::open(0.0, 90.0)),
            default: Default::Number(30.0),
            unit: "degrees",
            meaning: "no light outside this cone, ≥ inner_angle (between the two, smoothstep in cos θ)",
        },
    ],
};

#[derive(Clone, Debug, PartialEq)]
pub struct SpotLight {
    pub position: Vec3,
    /// Unit axis.
    pub direction: Vec3,
    /// I on the axis [W/sr].
    pub intensity: Spectrum,
    /// Warn's exponent n.
    pub exponent: f32,
    /// cos of the inner cone angle (full intensity inside).
    pub cos_inner: f32,
    /// cos of the outer cone angle (no light outside).
    pub cos_outer: f32,
}

impl SpotLight {
    /// The light of [`SPEC`]'s values.
    pub fn from_params(v: &Values) -> Result<Self, ParamError> {
        let position = super::vector(v, "position")?;
        let direction = match (v.has("direction"), v.vector("look_at")) {
            (true, None) => super::unit(v, "direction")?,
            (false, Some(l)) => (Vec3::from(l.map(|c| c as f32)) - position)
                .try_normalize()
                .ok_or_else(|| ParamError::new(&["look_at"], "must differ from position"))?,
            (true, Some(_)) => {
                return Err(ParamError::new(
                    &["look_at"],
                    "give direction or look_at, not both",
                ));
            }
            (false, None) => {
                return Err(ParamError::new(
                    &["direction"],
                    "missing required field (or look_at)",
                ));
            }
        };
        let (inner, outer) = (v.number("inner_angle")?, v.number("outer_angle")?);
        if inner > outer {
            return Err(ParamError::new(
                &["inner_angle", "outer_angle"],
                format!("inner_angle ({inner}°) must not exceed outer_angle ({outer}°)"),
            ));
        }
        Ok(Self {
            position,
            direction,
            intensity: v.colour("intensity")?,
            exponent: v.number("exponent")?,
            cos_inner: inner.to_radians().cos(),
            cos_outer: outer.to_radians().cos(),
        })
    }

    /// I(θ) / I on the axis, for lanes of cos θ.
    #[inline(always)]
    pub fn profile<L: Lane>(&self, cos: L) -> L {
        let width = (self.cos_inner - self.cos_outer).max(f32::MIN_POSITIVE);
        let t = ((cos - L::splat(self.cos_outer)) / L::splat(width)).min(L::splat(1.0));
        let edge = t * t * (L::splat(3.0) - L::splat(2.0) * t);
        let inside = cos.gt(L::splat(self.cos_outer));
        L::select(inside, cos.pow(self.exponent) * edge, L::splat(0.0))
    }

    /// For lanes of points p: wi towards the light, the distance d and
    /// E/I = profile(cos θ)/d² (0 outside the cone or at the light).
    #[inline(always)]
    pub fn incident<L: Lane>(&self, p: V3<L>) -> (V3<L>, L, L) {
        let (wi, d, d2, defined) = towards(self.position, p);
        let k = self.profile(V3::splat(self.direction).dot(-wi));
        (wi, d, L::select(defined, k / d2, L::splat(0.0)))
    }
}

impl Light for SpotLight {
    fn sample_li(&self, p: Vec3, _u: Vec2) -> Option<LightSample> {
        let (wi, d, k) = self.incident(V3::from(p));
        LightSample::delta(wi, d, self.intensity, k)
    }

    fn power(&self) -> Spectrum {
        // Midpoint rule in cos θ: ∫ I(θ) dω = 2π ∫ profile(c) dc over [cos_outer, 1].
        let n = 1024;
        let width = (1.0 - self.cos_outer) / n as f32;
        let sum: f32 = (0..n)
            .map(|i| self.profile(self.cos_outer + (i as f32 + 0.5) * width))
            .sum();
        self.intensity * (TAU * sum * width)
    }

    fn is_delta(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spot(exponent: f32, inner_deg: f32, outer_deg: f32) -> SpotLight {
        SpotLight {
            position: Vec3::new(0.0, 4.0, 0.0),
            direction: -Vec3::Y,
            intensity: Spectrum::gray(16.0),
            exponent,
            cos_inner: inner_deg.to_radians().cos(),
            cos_outer: outer_deg.to_radians().cos(),
        }
    }

    #[test]
    fn warns_model_inside_the_cone_and_darkness_outside() {
        let s = spot(2.0, 40.0, 50.0);
        // On the axis: E = I / d² = 16 / 16.
        let on = s.sample_li(Vec3::ZERO, Vec2::ZERO).unwrap();
        assert_eq!((on.value.r, on.wi, on.distance), (1.0, Vec3::Y, 4.0));
        // At 30° off the axis (inside the inner cone): I cos² 30° / d².
        let p = Vec3::new(4.0 * 30f32.to_radians().tan(), 0.0, 0.0);
        let e = s.sample_li(p, Vec2::ZERO).unwrap().value.r;
        let d2 = (s.position - p).length_squared();
        assert!((e - 16.0 * 0.75 / d2).abs() < 1e-5, "{e}");
        // Beyond the outer cone: nothing.
        let p = Vec3::new(4.0 * 55f32.to_radians().tan(), 0.0, 0.0);
        assert!(s.sample_li(p, Vec2::ZERO).is_none());
        // The edge falls off monotonically between the two angles.
        let mut last = f32::INFINITY;
        for deg in 40..=50 {
            let k = s.profile((deg as f32).to_radians().cos());
            assert!(k <= last);
            last = k;
        }
        assert_eq!(last, 0.0);
    }

    #[test]
    fn power_matches_the_closed_form_of_a_hard_cone() {
        // n = 0, inner = outer: Φ = 2π I (1 − cos θ_o); the smooth edge of
        // width zero is a hard edge.
        let s = spot(0.0, 30.0, 30.0);
        let want = TAU * 16.0 * (1.0 - 30f32.to_radians().cos());
        assert!((s.power().r - want).abs() < 1e-3 * want);
        // n = 1, hard edge: 2π I (1 − cos² θ_o) / 2.
        let s = spot(1.0, 60.0, 60.0);
        let want = TAU * 16.0 * (1.0 - 0.25) / 2.0;
        assert!((s.power().r - want).abs() < 1e-3 * want);
    }
}

//! Spot light (the course's "Strahler"): a point light whose intensity
//! depends on the angle θ from its axis (Warn 1983), with a smooth edge:
//!
//! I(θ) = I cos^n θ · s(cos θ),  E = I(θ) / d²,
//!
//! s rising smoothly (smoothstep) from 0 at the outer cone angle to 1 at the
//! inner one. Power Φ = 2π I ∫₀^θ_outer cos^n θ s(cos θ) sin θ dθ, by
//! quadrature (for n = 0 and a hard edge, 2π I (1 − cos θ_outer)).
//!
//! | parameter | meaning | unit | default |
//! |---|---|---|---|
//! | `position` | where the light is | m | required |
//! | `direction` | the axis (or `look_at`, a point on it) | – | required |
//! | `intensity` I | intensity on the axis per channel | W/sr | required |
//! | `exponent` n | Warn's falloff exponent | ≥ 0 | 0 |
//! | `inner_angle`, `outer_angle` | edge of the cone, 0 < inner ≤ outer < 90 | degrees | 20, 30 |

use std::f32::consts::TAU;

use glam::{Vec2, Vec3};

use super::{Light, LightSample, towards};
use crate::lanes::{Lane, V3};
use crate::spectrum::Spectrum;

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

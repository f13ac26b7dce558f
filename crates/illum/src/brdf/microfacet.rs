//! Microfacet terms: the distribution D of facet normals, the masking and
//! shadowing G, and the sampling of facet normals.
//!
//! The surface is a field of tiny perfect mirrors (Torrance and Sparrow
//! 1967; Cook and Torrance 1981). α is the angle between a facet normal
//! ω_m (the half vector H for reflection) and the mean normal N; m is the
//! RMS slope of the facets — the same number as the Beckmann α of pbrt and
//! Mitsuba.
//!
//! | term | formula |
//! |---|---|
//! | Beckmann, as the course writes it | D = exp(−tan²α / m²) / (4 m² cos⁴α) |
//! | Beckmann, normalized | D = exp(−tan²α / m²) / (π m² cos⁴α), ∫ D cos α dω = 1 |
//! | GGX / Trowbridge–Reitz (Walter et al. 2007) | D = m² / (π cos⁴α (m² + tan²α)²) |
//! | V-groove (Cook and Torrance 1981) | G = min(1, 2(N·H)(N·V)/(V·H), 2(N·H)(N·L)/(V·H)) |
//! | Smith, separable | G = G₁(L) G₁(V), G₁(ω) = 1 / (1 + Λ(ω)) |
//! | Λ for Beckmann | a = 1/(m tan θ): Λ = (erf(a) − 1)/2 + e^(−a²) / (2a√π) |
//! | Λ for GGX | Λ = (√(1 + m² tan²θ) − 1) / 2 |
//!
//! The course's D is π/4 times the normalized one, which is why its
//! Cook–Torrance model divides by π(N·L)(N·V) where the modern form divides
//! by 4(N·L)(N·V): the two are the same function.

use std::f32::consts::{PI, TAU};

use glam::{Vec2, Vec3};

/// The shape of the facet-normal distribution.
#[derive(Clone, Copy, Debug, PartialEq, Eq, strum::EnumString, strum::VariantNames)]
#[strum(serialize_all = "kebab-case")]
pub enum NormalDistribution {
    Beckmann,
    Ggx,
}

/// A facet-normal distribution of RMS slope m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Microfacet {
    pub distribution: NormalDistribution,
    /// m, the RMS slope of the facets (> 0).
    pub roughness: f32,
}

/// tan²θ of a unit vector in the local frame (∞ at the horizon).
fn tan2(w: Vec3) -> f32 {
    let c2 = w.z * w.z;
    (1.0 - c2).max(0.0) / c2
}

/// The error function, to 1.5·10⁻⁷ (Abramowitz and Stegun 7.1.26).
fn erf(x: f64) -> f64 {
    let t = 1.0 / (1.0 + 0.327_591_1 * x.abs());
    let poly = t
        * (0.254_829_592
            + t * (-0.284_496_736
                + t * (1.421_413_741 + t * (-1.453_152_027 + t * 1.061_405_429))));
    (1.0 - poly * (-x * x).exp()).copysign(x)
}

/// The course's Beckmann distribution D = exp(−tan²α/m²) / (4 m² cos⁴α).
pub fn beckmann_course(m: f32, cos_alpha: f32) -> f32 {
    if cos_alpha <= 0.0 {
        return 0.0;
    }
    let c2 = cos_alpha * cos_alpha;
    let t2 = (1.0 - c2) / c2;
    (-t2 / (m * m)).exp() / (4.0 * m * m * c2 * c2)
}

/// Cook and Torrance's V-groove masking and shadowing,
/// G = min(1, 2(N·H)(N·V)/(V·H), 2(N·H)(N·L)/(V·H)), local frame.
pub fn v_groove(wi: Vec3, wo: Vec3, h: Vec3) -> f32 {
    let vh = wo.dot(h);
    if vh <= 0.0 || wi.z <= 0.0 || wo.z <= 0.0 {
        return 0.0;
    }
    (2.0 * h.z * wo.z / vh).min(2.0 * h.z * wi.z / vh).min(1.0)
}

impl Microfacet {
    /// The normalized D(ω_m) [1/sr], ∫ D(ω_m) cos θ_m dω_m = 1.
    pub fn d(&self, wm: Vec3) -> f32 {
        if wm.z <= 0.0 {
            return 0.0;
        }
        let m2 = self.roughness * self.roughness;
        let c4 = (wm.z * wm.z) * (wm.z * wm.z);
        let t2 = tan2(wm);
        if !t2.is_finite() {
            return 0.0;
        }
        match self.distribution {
            NormalDistribution::Beckmann => (-t2 / m2).exp() / (PI * m2 * c4),
            NormalDistribution::Ggx => {
                let e = m2 + t2;
                m2 / (PI * c4 * e * e)
            }
        }
    }

    /// Smith's Λ(ω): the expected projected area of the facets that ω sees
    /// from behind, relative to the projected area of the mean surface.
    pub fn lambda(&self, w: Vec3) -> f32 {
        let t2 = tan2(w);
        if t2 == 0.0 {
            return 0.0;
        }
        if !t2.is_finite() {
            return f32::INFINITY;
        }
        let m = self.roughness as f64;
        match self.distribution {
            NormalDistribution::Beckmann => {
                let a = 1.0 / (m * (t2 as f64).sqrt());
                ((erf(a) - 1.0) * 0.5 + (-a * a).exp() / (2.0 * a * std::f64::consts::PI.sqrt()))
                    as f32
            }
            NormalDistribution::Ggx => (((1.0 + m * m * t2 as f64).sqrt() - 1.0) * 0.5) as f32,
        }
    }

    /// Smith's G₁(ω, ω_m) = 1 / (1 + Λ(ω)) where ω sees the facet's front.
    pub fn g1(&self, w: Vec3, wm: Vec3) -> f32 {
        if w.dot(wm) * w.z <= 0.0 {
            return 0.0;
        }
        1.0 / (1.0 + self.lambda(w))
    }

    /// The separable Smith masking–shadowing G = G₁(L) G₁(V).
    pub fn smith_g(&self, wi: Vec3, wo: Vec3, wm: Vec3) -> f32 {
        self.g1(wi, wm) * self.g1(wo, wm)
    }

    /// Draws a facet normal for the view direction `wo`: for Beckmann with
    /// density D(ω_m) cos θ_m; for GGX from the normals visible from `wo`
    /// (Heitz, "Sampling the GGX NormalDistribution of Visible Normals", JCGT
    /// 2018), density G₁(wo) max(0, wo·ω_m) D(ω_m) / cos θ_o.
    pub fn sample_wm(&self, wo: Vec3, u: Vec2) -> Vec3 {
        let m = self.roughness;
        match self.distribution {
            NormalDistribution::Beckmann => {
                let t2 = -m * m * (1.0 - u.x).ln();
                let cos = 1.0 / (1.0 + t2).sqrt();
                let sin = (1.0 - cos * cos).max(0.0).sqrt();
                let phi = TAU * u.y;
                Vec3::new(sin * phi.cos(), sin * phi.sin(), cos)
            }
            NormalDistribution::Ggx => {
                // Stretch the view into the configuration of unit roughness.
                let vh = Vec3::new(m * wo.x, m * wo.y, wo.z).normalize();
                let len2 = vh.x * vh.x + vh.y * vh.y;
                let t1 = if len2 > 0.0 {
                    Vec3::new(-vh.y, vh.x, 0.0) / len2.sqrt()
                } else {
                    Vec3::X
                };
                let t2 = vh.cross(t1);
                // A point on the projected disk, warped to the visible half.
                let r = u.x.sqrt();
                let phi = TAU * u.y;
                let p1 = r * phi.cos();
                let s = 0.5 * (1.0 + vh.z);
                let p2 = (1.0 - s) * (1.0 - p1 * p1).max(0.0).sqrt() + s * r * phi.sin();
                let nh = p1 * t1 + p2 * t2 + (1.0 - p1 * p1 - p2 * p2).max(0.0).sqrt() * vh;
                Vec3::new(m * nh.x, m * nh.y, nh.z.max(1e-7)).normalize()
            }
        }
    }

    /// The density [1/sr] of [`Microfacet::sample_wm`] for `wo`.
    pub fn pdf_wm(&self, wo: Vec3, wm: Vec3) -> f32 {
        match self.distribution {
            NormalDistribution::Beckmann => self.d(wm) * wm.z.max(0.0),
            NormalDistribution::Ggx => {
                if wo.z <= 0.0 {
                    return 0.0;
                }
                self.g1(wo, wm) * wo.dot(wm).max(0.0) * self.d(wm) / wo.z
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn direction(theta: f32, phi: f32) -> Vec3 {
        Vec3::new(
            theta.sin() * phi.cos(),
            theta.sin() * phi.sin(),
            theta.cos(),
        )
    }

    /// ∫ f(ω) dω over the upper hemisphere by the midpoint rule in (θ, φ).
    fn hemisphere_integral(f: impl Fn(Vec3) -> f64, n: usize) -> f64 {
        let (dt, dp) = (
            std::f64::consts::FRAC_PI_2 / n as f64,
            std::f64::consts::TAU / (2 * n) as f64,
        );
        let mut sum = 0.0;
        for i in 0..n {
            let t = (i as f64 + 0.5) * dt;
            for j in 0..2 * n {
                let p = (j as f64 + 0.5) * dp;
                sum += f(direction(t as f32, p as f32)) * t.sin() * dt * dp;
            }
        }
        sum
    }

    #[test]
    fn normalized_distributions_project_to_unit_area() {
        for distribution in [NormalDistribution::Beckmann, NormalDistribution::Ggx] {
            for roughness in [0.1f32, 0.3, 0.7] {
                let md = Microfacet {
                    distribution,
                    roughness,
                };
                let n = if roughness < 0.2 { 2000 } else { 600 };
                let area = hemisphere_integral(|w| md.d(w) as f64 * w.z as f64, n);
                assert!(
                    (area - 1.0).abs() < 1e-3,
                    "{distribution:?} m = {roughness}: {area}"
                );
            }
        }
    }

    #[test]
    fn the_course_beckmann_is_pi_over_4_times_the_normalized_one() {
        let md = Microfacet {
            distribution: NormalDistribution::Beckmann,
            roughness: 0.3,
        };
        for deg in [0.0f32, 10.0, 30.0, 60.0] {
            let w = direction(deg.to_radians(), 0.4);
            assert!(
                (beckmann_course(0.3, w.z) - PI / 4.0 * md.d(w)).abs() < 1e-5 * md.d(w).max(1.0)
            );
        }
        // Hand computation: m = 0.5, α = 30°: tan² = 1/3, cos⁴ = 9/16:
        // exp(−(1/3)/0.25) / (4 · 0.25 · 9/16) = e^(−4/3) · 16/9 = 0.468617.
        assert!((beckmann_course(0.5, 30f32.to_radians().cos()) - 0.468_617).abs() < 1e-5);
    }

    #[test]
    fn v_groove_matches_hand_computed_values() {
        // V at 60°, L at 30° on the other side (φ = π): H lies 15° from N
        // towards V, V·H = cos 45°, and G = min(1, 2·cos15°·cos60°/cos45°,
        // 2·cos15°·cos30°/cos45°) = min(1, 1.366, 2.366) = 1.
        let wo = direction(60f32.to_radians(), 0.0);
        let wi = direction(30f32.to_radians(), PI);
        assert!((v_groove(wi, wo, (wi + wo).normalize()) - 1.0).abs() < 1e-6);
        // Retro-reflection at 75°: H = V, N·H = N·V = cos 75°, V·H = 1, so
        // G = 2 cos² 75° = 0.133975 (the masking branch).
        let w = direction(75f32.to_radians(), 0.7);
        assert!((v_groove(w, w, w) - 0.133_975).abs() < 1e-5);
        // L at 80°, V at 20° on the other side: H at 30° from N towards L,
        // V·H = cos 50°: 2 cos30° cos80° / cos50° = 0.467911 (shadowing).
        let wi = direction(80f32.to_radians(), 0.0);
        let wo = direction(20f32.to_radians(), PI);
        assert!((v_groove(wi, wo, (wi + wo).normalize()) - 0.467_911).abs() < 1e-5);
    }

    #[test]
    fn smith_g1_obeys_the_visible_area_constraint() {
        // ∫ G₁(ω, ω_m) max(0, ω·ω_m) D(ω_m) dω_m = cos θ (Heitz 2014, eq. 2).
        for distribution in [NormalDistribution::Beckmann, NormalDistribution::Ggx] {
            for roughness in [0.2f32, 0.6] {
                let md = Microfacet {
                    distribution,
                    roughness,
                };
                for deg in [0.0f32, 45.0, 80.0] {
                    let w = direction(deg.to_radians(), 0.3);
                    let lhs = hemisphere_integral(
                        |m| (md.g1(w, m) * w.dot(m).max(0.0) * md.d(m)) as f64,
                        800,
                    );
                    assert!(
                        (lhs - w.z as f64).abs() < 2e-3,
                        "{distribution:?} m = {roughness} θ = {deg}: {lhs} vs {}",
                        w.z
                    );
                }
            }
        }
    }

    #[test]
    fn erf_matches_published_values() {
        for (x, want) in [
            (0.0, 0.0),
            (0.5, 0.520_499_877_8),
            (1.0, 0.842_700_792_9),
            (2.0, 0.995_322_265_0),
            (-1.0, -0.842_700_792_9),
        ] {
            assert!((erf(x) - want).abs() < 2e-7, "erf({x})");
        }
    }
}

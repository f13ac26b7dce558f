//! The direct renderer: one camera ray per sample, the closest hit, and the
//! local illumination model there ([`crate::shade`]) with shadow rays for the
//! visibility term. Emitting surfaces seen directly show their radiance L_e
//! (from the front side); rays that leave the scene see the environment
//! light's radiance, or black. A perfect
//! mirror (a delta BRDF) reflects what its mirror ray sees, recursively
//! (Whitted 1980), up to `max_depth` path segments (1: only what the camera
//! ray hits; each mirror bounce adds one).
//!
//! L(x → eye) = L_e(x) + r_a I_a + Σ_i f_r(wi, wo) E_i cos θ_i V_i
//!              [+ F(θ) L(x_mirror → x) for a mirror]

use crate::brdf::Brdf;
use crate::geometry::Ray;
use crate::sampling::PixelSampler;
use crate::scene::Scene;
use crate::shade::{RayCount, Shading, Surface, Traced, environment, local_illumination};
use crate::spectrum::Spectrum;

/// The radiance arriving along the camera ray, −d.
pub fn radiance(
    scene: &Scene,
    shading: &Shading,
    ray: &Ray,
    sampler: &mut PixelSampler,
    rays: &mut RayCount,
) -> Spectrum {
    let mut l = Spectrum::BLACK;
    let mut weight = Spectrum::WHITE;
    let mut ray = *ray;
    for segment in 1..=scene.settings.trace.max_depth {
        rays.0 += 1;
        let Some(it) = scene.intersect(&ray, f32::INFINITY) else {
            if let Some((_, sky)) = environment(scene, shading) {
                l += weight * sky.radiance(ray.d.normalize());
            }
            break;
        };
        let wo = -ray.d.normalize();
        let material = &shading.materials[it.material as usize];
        if it.ng.dot(wo) > 0.0 {
            l += weight * material.emission;
        }
        l += weight * local_illumination(scene, shading, &Traced, &it, wo, sampler, rays);
        // Follow the mirror ray of a delta BRDF while segments remain (not
        // from the back of a one-sided surface).
        let behind = !material.two_sided && it.ng.dot(wo) < 0.0;
        if !material.model.is_delta() || segment == scene.settings.trace.max_depth || behind {
            break;
        }
        let surface = Surface::new(shading, &it, wo);
        let Some(s) = material.model.sample(surface.wo_local, sampler.next_2d()) else {
            break;
        };
        let wi = surface.frame.to_world(s.wi);
        if wi.dot(surface.ng) <= 0.0 {
            break;
        }
        weight *= s.f * (s.wi.z / s.pdf);
        ray = surface.spawn(wi);
    }
    l
}

#[cfg(test)]
mod tests {
    use std::f32::consts::PI;

    use glam::Vec3;

    use super::*;
    use crate::test_support::{Rng, scene, trace};

    /// A wall in the plane x = 0 at millimetre scale, far from the origin in
    /// y and z, lit by one point light.
    const WALL: &str = r#"
        [camera]
        eye = [800, 3000, 2000]
        look_at = [0, 3000, 2000]
        [[material]]
        name = "wall"
        model = "lambert"
        reflectance = 0.6
        [[material]]
        name = "lamp"
        model = "lambert"
        emission = [3, 2, 1]
        [[light]]
        type = "point"
        position = [300, 3200, 2100]
        intensity = 90000
        [[light]]
        type = "ambient"
        intensity = 0.01
        [[shape]]
        type = "quad"
        corner = [0, 2000, 1000]
        u = [0, 2000, 0]
        v = [0, 0, 2000]
        material = "wall"
    "#;

    #[test]
    fn lambert_under_a_point_light_matches_the_closed_form_everywhere() {
        // L = ρ/π · I cos θ / d² + ρ I_a at every point: no shadow acne.
        let s = scene(WALL);
        let light = Vec3::new(300.0, 3200.0, 2100.0);
        let mut rng = Rng::new(3);
        for i in 0..5000 {
            let target = Vec3::new(0.0, rng.range(2100.0, 3900.0), rng.range(1100.0, 2900.0));
            let eye = Vec3::new(800.0, 3000.0, 2000.0);
            let ray = Ray::new(eye, (target - eye).normalize());
            let mut sampler = PixelSampler::new(0, i, 0, 1);
            let l = radiance(
                &s,
                &Shading::of(&s),
                &ray,
                &mut sampler,
                &mut RayCount::default(),
            );
            let to = light - target;
            let cos = to.x / to.length();
            let want = 0.6 / PI * 90000.0 * cos / to.length_squared() + 0.6 * 0.01;
            assert!(
                (l.r - want).abs() < 1e-4 * want,
                "ray {i} at {target}: {} vs {want}",
                l.r
            );
        }
    }

    #[test]
    fn an_occluder_leaves_only_the_ambient_term() {
        // A sphere between the light and the wall point straight below it.
        let text = format!(
            "{WALL}\n[[shape]]\ntype = \"sphere\"\ncenter = [150, 3100, 2050]\nradius = 20\nmaterial = \"wall\"\n"
        );
        let s = scene(&text);
        // The shadow of the sphere's centre on the wall: along light → centre.
        let (light, c) = (
            Vec3::new(300.0, 3200.0, 2100.0),
            Vec3::new(150.0, 3100.0, 2050.0),
        );
        let shadow = light + (c - light) * (300.0 / 150.0);
        let eye = Vec3::new(800.0, 3000.0, 2000.0);
        let ray = Ray::new(eye, (shadow - eye).normalize());
        let (l, rays) = trace(&s, &ray);
        assert!((l.r - 0.6 * 0.01).abs() < 1e-7, "{l:?}");
        assert_eq!(rays, 2, "one camera ray and one shadow ray");
    }

    #[test]
    fn emitters_show_their_radiance_from_the_front_only() {
        let text = format!(
            "{WALL}\n[[shape]]\ntype = \"quad\"\ncorner = [400, 2900, 1900]\nu = [0, 0, 200]\nv = [0, 200, 0]\nmaterial = \"lamp\"\n"
        );
        let s = scene(&text);
        // Normal u × v = (0, 0, 200) × (0, 200, 0) = −x·40000: faces the wall.
        let to_front = Ray::new(Vec3::new(100.0, 3000.0, 2000.0), Vec3::X);
        let to_back = Ray::new(Vec3::new(800.0, 3000.0, 2000.0), -Vec3::X);
        let front = trace(&s, &to_front).0;
        let back = trace(&s, &to_back).0;
        // Front: L_e plus the lamp's own reflection (default ρ = 0.8) of the
        // point light, which is on its front side, and of the ambient term.
        let to = Vec3::new(300.0, 3200.0, 2100.0) - Vec3::new(400.0, 3000.0, 2000.0);
        let reflected =
            0.8 / PI * 90000.0 * (-to.x / to.length()) / to.length_squared() + 0.8 * 0.01;
        assert!((front.r - (3.0 + reflected)).abs() < 1e-5, "{front:?}");
        assert!((front.b - (1.0 + reflected)).abs() < 1e-5, "{front:?}");
        assert!(back.r < 1.0, "the back side does not emit: {back:?}");
    }
}

#[cfg(test)]
mod mirror_tests {
    use glam::Vec3;

    use super::*;
    use crate::test_support::{scene, trace};

    #[test]
    fn a_mirror_shows_what_its_mirror_ray_sees_times_fresnel() {
        // A mirror plane z = 0 facing +z with F₀ = 0.8 (Schlick), and an
        // emitting quad of radiance 5 facing it; the camera looks at the
        // mirror at 45° and sees the emitter: L = F(45°) · 5.
        let text = "[camera]\neye = [0, -5, 5]\nlook_at = [0, 0, 0]\n[render]\nmax_depth = 2\n\
            [[material]]\nname = \"m\"\nmodel = \"mirror\"\nf0 = 0.8\n\
            [[material]]\nname = \"lamp\"\nmodel = \"lambert\"\nreflectance = 0\nemission = 5\n\
            [[shape]]\ntype = \"quad\"\ncorner = [-10, -10, 0]\nu = [20, 0, 0]\nv = [0, 20, 0]\nmaterial = \"m\"\n\
            [[shape]]\ntype = \"quad\"\ncorner = [-10, 10, -10]\nu = [20, 0, 0]\nv = [0, 0, 40]\nmaterial = \"lamp\"\n";
        let s = scene(text);
        let ray = Ray::new(
            Vec3::new(0.0, -5.0, 5.0),
            Vec3::new(0.0, 1.0, -1.0).normalize(),
        );
        let (l, rays) = trace(&s, &ray);
        let c = 45f32.to_radians().cos();
        let f = 0.8 + 0.2 * (1.0 - c).powi(5);
        assert!((l.r - f * 5.0).abs() < 1e-4, "{l:?}");
        assert_eq!(rays, 2, "the camera ray and one mirror ray");
        // With max_depth = 1 the mirror ray is not followed: black.
        let mut s1 = s.clone();
        s1.settings.trace.max_depth = 1;
        let l = trace(&s1, &ray).0;
        assert_eq!(l, Spectrum::BLACK);
    }
}

#[cfg(test)]
mod light_tests {
    use std::f32::consts::PI;

    use glam::Vec3;

    use super::*;
    use crate::test_support::{scene, trace};

    const FLOOR: &str = "[camera]\neye = [0, 5, 5]\nlook_at = [0, 0, 0]\n[[material]]\nname = \"f\"\nmodel = \"lambert\"\nreflectance = 0.5\n\
        [[shape]]\ntype = \"quad\"\ncorner = [-50, 0, 50]\nu = [100, 0, 0]\nv = [0, 0, -100]\nmaterial = \"f\"\n";

    fn at(s: &Scene, target: Vec3) -> Spectrum {
        let eye = Vec3::new(0.0, 5.0, 5.0);
        let ray = Ray::new(eye, (target - eye).normalize());
        trace(s, &ray).0
    }

    #[test]
    fn a_directional_light_gives_rho_over_pi_e_cos_everywhere_and_casts_parallel_shadows() {
        // Light travelling along (1, −2, 0)/√5: cos θ = 2/√5 on the floor.
        let text = format!(
            "{FLOOR}[[light]]\ntype = \"directional\"\ndirection = [1, -2, 0]\nirradiance = 3\n\
             [[shape]]\ntype = \"sphere\"\ncenter = [-1, 2, 0]\nradius = 0.5\nmaterial = \"f\"\n"
        );
        let s = scene(&text);
        let want = 0.5 / PI * 3.0 * 2.0 / 5f32.sqrt();
        for x in [3.0f32, 8.0, -10.0] {
            let l = at(&s, Vec3::new(x, 0.0, 1.5));
            assert!((l.r - want).abs() < 1e-4 * want, "{x}: {l:?}");
        }
        // The sphere's centre shadows the floor point where the light ray
        // through it lands: (−1, 2, 0) + 1·(1, −2, 0) = (0, 0, 0).
        assert_eq!(at(&s, Vec3::new(0.0, 0.0, 0.0)), Spectrum::BLACK);
    }

    #[test]
    fn a_spot_light_lights_its_cone_only() {
        let text = format!(
            "{FLOOR}[[light]]\ntype = \"spot\"\nposition = [0, 4, 0]\nlook_at = [0, 0, 0]\nintensity = 16\n\
             exponent = 1\ninner_angle = 20\nouter_angle = 25\n"
        );
        let s = scene(&text);
        // Straight below: E = I/d² = 1, cos θ_i = 1.
        assert!((at(&s, Vec3::ZERO).r - 0.5 / PI).abs() < 1e-5);
        // At 15° off the axis: I cos 15° / d² · cos 15° (Warn n = 1, then N·L).
        let x = 4.0 * 15f32.to_radians().tan();
        let d2 = 16.0 + x * x;
        let c = 15f32.to_radians().cos();
        let want = 0.5 / PI * 16.0 * c / d2 * c;
        assert!((at(&s, Vec3::new(x, 0.0, 0.0)).r - want).abs() < 1e-4 * want);
        // At 30°, outside the outer cone: dark.
        assert_eq!(
            at(&s, Vec3::new(4.0 * 30f32.to_radians().tan(), 0.0, 0.0)),
            Spectrum::BLACK
        );
    }
}

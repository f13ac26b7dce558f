//! Area light: a diffuse emitter of constant radiance L [W/(m² sr)] over the
//! front side of a shape (a quad or any mesh, a disk, a sphere). A shape
//! whose material has an emission is one. What it sends to a point x:
//!
//! L_o(x) = ∫_A f_r L cos θ_i cos θ' / r² V dA,
//!
//! θ' the angle between the light's normal at y and the direction y → x.
//! Sampled by area: y with density p_A = 1/A (triangles chosen by their
//! share of the area), turned into a density per solid angle with
//! dω = cos θ' / r² dA (`radiometry::solid_angle_density_from_area`).
//! A sphere seen from outside is sampled uniformly within the cone of
//! directions it subtends, sin θ_max = r / |x − c|, p_ω = 1 / (2π (1 − cos θ_max)).
//! Power Φ = π L A.

use std::f32::consts::{PI, TAU};
use std::sync::Arc;

use glam::{Vec2, Vec3};

use super::{Light, LightSample, Reached};
use crate::distribution::Distribution1D;
use crate::geometry::{Disk, Frame, Sphere, uniform_sphere, unit_circle};
use crate::lanes::{Lane, V3};
use crate::radiometry::{solid_angle_density_from_area, solid_angle_jacobian};
use crate::spectrum::Spectrum;

/// The shape of an area light, in world space.
#[derive(Clone, Debug, PartialEq)]
pub enum Emitter {
    /// Triangles, each facing (p1 − p0) × (p2 − p0), drawn in proportion
    /// to their areas.
    Triangles {
        triangles: Vec<[Vec3; 3]>,
        /// Each triangle's unit normal.
        normals: Vec<Vec3>,
        by_area: Distribution1D,
        area: f32,
    },
    /// Emits outwards.
    Sphere(Sphere),
    /// Emits towards its normal.
    Disk(Disk),
}

impl Emitter {
    /// Triangles as an emitter; `None` when their area is zero.
    pub fn triangles(triangles: Vec<[Vec3; 3]>) -> Option<Self> {
        let areas: Vec<f32> = triangles
            .iter()
            .map(|[p0, p1, p2]| 0.5 * (*p1 - *p0).cross(*p2 - *p0).length())
            .collect();
        let area = areas.iter().map(|&a| a as f64).sum::<f64>() as f32;
        Some(Self::Triangles {
            by_area: Distribution1D::new(areas)?,
            normals: triangles
                .iter()
                .map(|[p0, p1, p2]| (*p1 - *p0).cross(*p2 - *p0).normalize_or_zero())
                .collect(),
            triangles,
            area,
        })
    }

    /// Surface area A.
    pub fn area(&self) -> f32 {
        match self {
            Self::Triangles { area, .. } => *area,
            Self::Sphere(s) => 4.0 * PI * s.radius * s.radius,
            Self::Disk(d) => d.area(),
        }
    }
}

/// A diffuse area light.
#[derive(Clone, Debug, PartialEq)]
pub struct AreaLight {
    /// L [W/(m² sr)].
    pub radiance: Spectrum,
    /// Shared, so that specializing the light to wavelengths copies no geometry.
    pub shape: Arc<Emitter>,
}

/// A point y on the light with its unit normal and density per unit area.
struct AreaPoint {
    y: Vec3,
    n: Vec3,
    pdf_area: f32,
}

/// The point of the triangle (p0, p0 + e1, p0 + e2) (`[p0, e1, e2]`) at
/// the barycentrics (1 − √u, √u (1 − v), √u v): uniform on the triangle
/// for uniform (u, v). For any lanes.
#[inline(always)]
pub fn triangle_point<L: Lane>([p0, e1, e2]: [V3<L>; 3], u: L, v: L) -> V3<L> {
    let s = u.sqrt();
    let (a, b) = (s * (L::splat(1.0) - v), s * v);
    p0 + e1.scale(a) + e2.scale(b)
}

/// What a shaded point p sees of a point y on an area light (unit normal
/// n): the unit direction wi towards y, the distance and the Jacobian
/// r² / |cos θ'| from area to solid angle; valid where y's front side
/// (−wi · n > 0: the light is one-sided) faces p and the Jacobian is
/// finite. For any lanes.
#[inline(always)]
pub fn towards_point<L: Lane>(y: V3<L>, n: V3<L>, p: V3<L>) -> Seen<L> {
    let to = y - p;
    let d2 = to.dot(to);
    let distance = d2.sqrt();
    let wi = to / distance;
    let cos_light = -wi.dot(n);
    let (jacobian, finite) = solid_angle_jacobian(cos_light, d2);
    Seen {
        wi,
        distance,
        jacobian,
        valid: L::and(cos_light.gt(L::splat(0.0)), finite),
    }
}

/// [`towards_point`]'s answer.
#[derive(Clone, Copy, Debug)]
pub struct Seen<L: Lane> {
    pub wi: V3<L>,
    pub distance: L,
    pub jacobian: L,
    pub valid: L::Mask,
}

impl AreaLight {
    /// y drawn uniformly by area.
    fn sample_area(&self, u: Vec2) -> AreaPoint {
        match &*self.shape {
            Emitter::Triangles {
                triangles,
                normals,
                by_area,
                area,
            } => {
                // Pick a triangle with u.x, then reuse what is left of u.x.
                let (i, _, ux) = by_area.sample_discrete(u.x);
                let [p0, p1, p2] = triangles[i];
                let edges = [p0, p1 - p0, p2 - p0].map(V3::from);
                AreaPoint {
                    y: triangle_point(edges, ux, u.y).into(),
                    n: normals[i],
                    pdf_area: 1.0 / area,
                }
            }
            Emitter::Sphere(s) => {
                let n = uniform_sphere(u);
                AreaPoint {
                    y: s.center + s.radius * n,
                    n,
                    pdf_area: 1.0 / self.shape.area(),
                }
            }
            Emitter::Disk(d) => AreaPoint {
                y: d.point(d.radius * u.x.sqrt(), u.y),
                n: d.normal,
                pdf_area: 1.0 / d.area(),
            },
        }
    }

    /// The sphere's cone seen from p: 1 − cos θ_max, if p is outside.
    fn cone(s: &Sphere, p: Vec3) -> Option<(Vec3, f32, f32)> {
        let to = s.center - p;
        let dc2 = to.length_squared();
        let sin2_max = s.radius * s.radius / dc2;
        if sin2_max >= 1.0 || sin2_max.is_nan() {
            return None;
        }
        let cos_max = (1.0 - sin2_max).sqrt();
        // 1 − cos θ_max without cancellation.
        Some((to, dc2, sin2_max / (1.0 + cos_max)))
    }

    fn sample_cone(&self, s: &Sphere, p: Vec3, u: Vec2) -> Option<LightSample> {
        let (to, dc2, one_minus_cos_max) = Self::cone(s, p)?;
        let dc = dc2.sqrt();
        let x = u.x * one_minus_cos_max; // 1 − cos θ
        let cos = 1.0 - x;
        let sin2 = (x * (2.0 - x)).max(0.0);
        let (cos_phi, sin_phi) = unit_circle(u.y);
        let sin = sin2.sqrt();
        let wi = Frame::from_normal(to / dc).to_world(Vec3::new(sin * cos_phi, sin * sin_phi, cos));
        // The nearer intersection along wi: d = d_c cos θ − √(r² − d_c² sin² θ).
        let distance = dc * cos - (s.radius * s.radius - dc2 * sin2).max(0.0).sqrt();
        Some(LightSample {
            wi,
            distance,
            value: self.radiance,
            pdf: 1.0 / (TAU * one_minus_cos_max),
        })
    }
}

impl Light for AreaLight {
    fn sample_li(&self, p: Vec3, u: Vec2) -> Option<LightSample> {
        if let Emitter::Sphere(s) = &*self.shape {
            // From inside, the sphere's outward-facing side is never seen.
            return self.sample_cone(s, p, u);
        }
        let a = self.sample_area(u);
        let seen = towards_point(a.y.into(), a.n.into(), p.into());
        seen.valid.then(|| LightSample {
            wi: seen.wi.into(),
            distance: seen.distance,
            value: self.radiance,
            pdf: a.pdf_area * seen.jacobian,
        })
    }

    fn pdf_li(&self, p: Vec3, wi: Vec3, reached: Reached) -> f32 {
        let Reached::Surface { point, normal } = reached else {
            return 0.0;
        };
        if let Emitter::Sphere(s) = &*self.shape {
            return Self::cone(s, p).map_or(0.0, |(.., omc)| 1.0 / (TAU * omc));
        }
        let d2 = (point - p).length_squared();
        solid_angle_density_from_area(wi.dot(normal), d2).map_or(0.0, |j| j / self.shape.area())
    }

    fn power(&self) -> Spectrum {
        PI * self.shape.area() * self.radiance
    }

    fn is_delta(&self) -> bool {
        false
    }
}

#[cfg(test)]
mod tests {
    use glam::DVec3;

    use super::*;
    use crate::radiometry::solid_angle;
    use crate::test_support::Rng;

    fn light(shape: Emitter) -> AreaLight {
        AreaLight {
            radiance: Spectrum::gray(1.0),
            shape: Arc::new(shape),
        }
    }

    /// E[1/p_ω] over the light's samples from p: the solid angle the
    /// light's front side subtends (samples from behind count 0), with its
    /// standard error; and checks that pdf_li agrees with each sample's pdf.
    fn solid_angle_estimate(l: &AreaLight, p: Vec3, n: u32) -> (f64, f64) {
        let mut rng = Rng::new(17);
        let mut e = crate::stats::Estimate::default();
        for _ in 0..n {
            let u = Vec2::new(rng.f32(), rng.f32());
            let x = match l.sample_li(p, u) {
                Some(s) => {
                    let y = p + s.distance * s.wi;
                    let normal = match &*l.shape {
                        Emitter::Sphere(sp) => sp.normal_at(y),
                        Emitter::Disk(d) => d.normal,
                        Emitter::Triangles { triangles, .. } => {
                            let [a, b, c] = triangles[0];
                            (b - a).cross(c - a).normalize()
                        }
                    };
                    let pdf = l.pdf_li(p, s.wi, Reached::Surface { point: y, normal });
                    assert!(
                        (pdf - s.pdf).abs() <= 1e-3 * s.pdf,
                        "pdf_li {pdf} vs sample pdf {}",
                        s.pdf
                    );
                    1.0 / s.pdf as f64
                }
                None => 0.0,
            };
            e.add(x);
        }
        e.result()
    }

    fn d(v: Vec3) -> DVec3 {
        v.as_dvec3()
    }

    #[test]
    fn a_quads_samples_measure_its_solid_angle() {
        // Two triangles of a 2 × 1 quad in the plane y = 1 facing down, and
        // a point off to the side below it; Van Oosterom–Strackee's closed form.
        let (c, u, v) = (
            Vec3::new(-0.5, 1.0, -0.3),
            Vec3::new(0.0, 0.0, 1.0),
            Vec3::new(2.0, 0.0, 0.0),
        );
        let tris = vec![[c, c + v, c + u + v], [c, c + u + v, c + u]]; // normal v × u = −y
        let l = light(Emitter::triangles(tris).unwrap());
        let p = Vec3::new(1.7, 0.2, 0.9);
        let (est, err) = solid_angle_estimate(&l, p, 200_000);
        let want = solid_angle::polygon(&[d(c), d(c + u), d(c + u + v), d(c + v)], d(p));
        assert!((est - want).abs() < 4.0 * err, "{est} ± {err} vs {want}");
        // From above the quad sees only its back: nothing.
        assert_eq!(
            solid_angle_estimate(&l, Vec3::new(0.5, 2.0, 0.0), 1000).0,
            0.0
        );
    }

    #[test]
    fn a_disks_samples_measure_its_solid_angle_off_axis() {
        let disk = Disk {
            center: Vec3::new(0.0, 2.0, 0.0),
            normal: -Vec3::Y,
            radius: 0.8,
        };
        let l = light(Emitter::Disk(disk));
        let p = Vec3::new(1.1, 0.0, -0.4);
        let (est, err) = solid_angle_estimate(&l, p, 200_000);
        let want = solid_angle::disk(d(disk.center), d(disk.normal), 0.8, d(p)).unwrap();
        assert!((est - want).abs() < 4.0 * err, "{est} ± {err} vs {want}");
        assert!((l.power().r - PI * PI * 0.64).abs() < 1e-4, "Φ = π L A");
    }

    #[test]
    fn a_sphere_is_sampled_in_the_cone_it_subtends() {
        let s = Sphere {
            center: Vec3::new(0.3, -0.2, 5.0),
            radius: 1.5,
        };
        let l = light(Emitter::Sphere(s));
        let p = Vec3::new(0.0, 0.0, 0.0);
        let (est, err) = solid_angle_estimate(&l, p, 10_000);
        let dist = (s.center - p).length() as f64;
        let want = solid_angle::sphere(1.5, dist).unwrap();
        assert!((est - want).abs() < 1e-5 * want, "{est} ± {err} vs {want}");
        // Every sampled direction meets the sphere, at the distance given.
        let mut rng = Rng::new(4);
        for _ in 0..10_000 {
            let u = Vec2::new(rng.f32(), rng.f32());
            let ls = l.sample_li(p, u).unwrap();
            let t = s
                .intersect(&crate::geometry::Ray::new(p, ls.wi), f32::INFINITY)
                .expect("the direction meets the sphere");
            assert!((t - ls.distance).abs() < 1e-3 * t, "{t} vs {}", ls.distance);
        }
        // From inside, the outward-facing emitter is not seen.
        assert!(l.sample_li(s.center, Vec2::splat(0.5)).is_none());
    }
}

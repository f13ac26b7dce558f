//! The local model at the rasterizer's points: one at a time through
//! [`crate::shade::local_illumination`], or eight at a time ([`super::packet`])
//! where the material and the lights allow it.

use super::packet::ShadePoint;
use super::{Rasterizer, ShadowMaps};
use crate::geometry::TriangleRef;
use crate::lanes::WIDTH;
use crate::sampling::PixelSampler;
use crate::scene::Interaction;
use crate::shade::{RayCount, Unshadowed, local_illumination};
use crate::spectrum::Rgb;
use glam::Vec3;

impl Rasterizer<'_> {
    /// The lighting model at world point `p` with unit normal `n`, seen
    /// from the eye, plus the emission of a front side.
    pub(super) fn shade(&self, p: Vec3, n: Vec3, material: u32) -> Rgb {
        let wo = (self.scene.camera.eye - p).normalize_or_zero();
        let it = Interaction {
            p,
            p_error: Vec3::ZERO,
            ng: n,
            ns: n,
            material,
            object: u32::MAX,
            triangle: TriangleRef::NONE,
            t: 0.0,
        };
        // The same light sample points for every shaded point: area lights
        // act as fixed stratified point lights, without noise.
        let mut sampler = PixelSampler::new(self.scene.settings.seed, 0, 0, 1);
        let rays = &mut RayCount::default();
        let mut l = if self.maps.is_empty() {
            local_illumination(
                self.scene,
                &self.shading,
                &Unshadowed,
                &it,
                wo,
                &mut sampler,
                rays,
            )
        } else {
            let maps = ShadowMaps(&self.maps);
            local_illumination(
                self.scene,
                &self.shading,
                &maps,
                &it,
                wo,
                &mut sampler,
                rays,
            )
        };
        if n.dot(wo) > 0.0 {
            l += self.shading.materials[material as usize].emission;
        }
        l
    }

    /// [`Rasterizer::shade`] for every point, eight at a time where the
    /// lights and the material allow it.
    pub(super) fn shade_points(&self, points: &[ShadePoint], out: &mut [Rgb]) {
        debug_assert_eq!(points.len(), out.len());
        let mut i = 0;
        while i < points.len() {
            let material = points[i].material;
            let run = points[i..]
                .iter()
                .take_while(|q| q.material == material)
                .count();
            let (group, colours) = (&points[i..i + run], &mut out[i..i + run]);
            match &self.packets {
                Some(packets) if packets.supports(material) => packets.shade(group, colours),
                _ => {
                    for (q, c) in group.iter().zip(colours) {
                        *c = self.shade(q.p, q.n.normalize_or_zero(), q.material);
                    }
                }
            }
            i += run;
        }
    }

    /// L_o (into red, green and blue arrays) of the points given as the
    /// arrays of the x, y, z of their positions and of their normals,
    /// with materials `tags`: runs of eight-point groups of one material
    /// that has a form over lanes in lanes, the other groups through
    /// [`Rasterizer::shade_points`]. All arrays hold at least `tags.len()`
    /// rounded up to a multiple of eight values.
    pub(super) fn shade_lanes(&self, values: [&[f32]; 6], tags: &[u32], out: [&mut [f32]; 3]) {
        let groups = tags.len().div_ceil(WIDTH);
        // The material of group g, if all its points share one that has a
        // form over lanes.
        let lane_material = |g: usize| {
            let tags = &tags[g * WIDTH..tags.len().min((g + 1) * WIDTH)];
            let m = tags[0];
            let packets = self.packets.as_ref()?;
            (packets.supports(m) && tags.iter().all(|&t| t == m)).then_some(m)
        };
        let [r, gr, b] = out;
        let mut g = 0;
        while g < groups {
            if let (Some(material), Some(packets)) = (lane_material(g), &self.packets) {
                let end = (g + 1..groups)
                    .find(|&h| lane_material(h) != Some(material))
                    .unwrap_or(groups);
                let range = g * WIDTH..end * WIDTH;
                let arrays = |k: usize| &values[k][range.clone()];
                packets.shade_arrays(
                    material,
                    [arrays(0), arrays(1), arrays(2)],
                    [arrays(3), arrays(4), arrays(5)],
                    [
                        &mut r[range.clone()],
                        &mut gr[range.clone()],
                        &mut b[range.clone()],
                    ],
                );
                g = end;
                continue;
            }
            let (i, count) = (g * WIDTH, WIDTH.min(tags.len() - g * WIDTH));
            let point = |k: usize| {
                let v = |j: usize| values[j][i + k];
                ShadePoint {
                    p: Vec3::new(v(0), v(1), v(2)),
                    n: Vec3::new(v(3), v(4), v(5)),
                    material: tags[i + k],
                }
            };
            let points: [ShadePoint; WIDTH] = std::array::from_fn(|k| point(k.min(count - 1)));
            let mut l = [Rgb::BLACK; WIDTH];
            self.shade_points(&points[..count], &mut l[..count]);
            for (k, l) in l[..count].iter().enumerate() {
                [r[i + k], gr[i + k], b[i + k]] = [l.r, l.g, l.b];
            }
            g += 1;
        }
    }
}

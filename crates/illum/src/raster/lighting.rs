//! The per-frame lighting of flat and Gouraud shading: the local model
//! once per polygon (at its centroid, with its face normal) or once per
//! vertex (with its vertex normal), in parallel chunks.

use super::Rasterizer;
use super::packet::{ShadePoint, SurfaceLanes};
use crate::lanes::WIDTH;
use crate::scene::ShadingMode;
use crate::spectrum::Rgb;
use rayon::prelude::*;

/// Polygons or vertices per parallel chunk of flat and Gouraud lighting.
const LIGHT_CHUNK: usize = 1024;
const _: () = assert!(LIGHT_CHUNK.is_multiple_of(WIDTH));

impl Rasterizer<'_> {
    /// Vertex `v`'s colour, as Gouraud shading interpolates it.
    #[inline(always)]
    pub(super) fn colour_of(&self, v: usize) -> [f32; 3] {
        self.colours[v].to_array()
    }

    /// Vertex `v`'s position and normal, as Phong shading interpolates them.
    #[inline(always)]
    pub(super) fn surface_of(&self, v: usize) -> [f32; 6] {
        let (p, n) = (self.mesh.positions[v], self.mesh.normals[v]);
        [p.x, p.y, p.z, n.x, n.y, n.z]
    }

    /// The per-frame lighting of flat polygons or Gouraud vertices.
    pub(super) fn light(&mut self) {
        let shading = self.settings.shading;
        if shading == ShadingMode::Phong {
            return;
        }
        if self.lit.as_ref().is_none_or(|(mode, _)| *mode != shading) {
            self.lit = Some((shading, self.lit_points(shading)));
        }
        let mut colours = std::mem::take(&mut self.colours);
        let lit = &self.lit.as_ref().unwrap().1;
        let clamp = shading == ShadingMode::Gouraud && self.settings.clamp_vertex_colours;
        // Every colour is written below: resized, not cleared.
        colours.resize(lit.len, Rgb::BLACK);
        colours
            .par_chunks_mut(LIGHT_CHUNK)
            .enumerate()
            .for_each(|(chunk, out)| {
                let points = chunk * LIGHT_CHUNK..chunk * LIGHT_CHUNK + out.len();
                let lanes = points.start..points.end.next_multiple_of(WIDTH);
                let values = lit.arrays().map(|v| &v[lanes.clone()]);
                let mut l = [[0.0; LIGHT_CHUNK]; 3];
                let [r, g, b] = &mut l;
                self.shade_lanes(values, &lit.tags[points], [r, g, b]);
                for (k, c) in out.iter_mut().enumerate() {
                    *c = Rgb::new(l[0][k], l[1][k], l[2][k]);
                    if clamp {
                        *c = c.map(|x| x.clamp(0.0, 1.0));
                    }
                }
            });
        self.colours = colours;
    }

    /// The points flat shading (polygon centroids with face normals) or
    /// Gouraud shading (vertices with vertex normals) lights.
    pub(super) fn lit_points(&self, shading: ShadingMode) -> SurfaceLanes {
        let mesh = &self.mesh;
        if shading == ShadingMode::Flat {
            SurfaceLanes::of(mesh.polygons.len(), |k| {
                let p = &mesh.polygons[k];
                ShadePoint {
                    p: p.centroid,
                    n: p.normal,
                    material: p.material,
                }
            })
        } else {
            SurfaceLanes::of(mesh.positions.len(), |k| ShadePoint {
                p: mesh.positions[k],
                n: mesh.normals[k],
                material: self.vertex_material[k],
            })
        }
    }
}

//! Shadow maps: the visibility term V for the rasterizer's delta lights.
//!
//! The scene's triangles are drawn from the light into a depth map (the
//! same setup, clipping and fill rule as the camera's view): a spot light
//! through the cone of its outer angle, a point light into the six faces
//! of a cube (92° each, so that lookups near a seam stay inside), a
//! directional light from far away along its direction
//! over the scene's bounding sphere. A point p is lit (V = 1) if nothing in
//! the map is nearer to the light than p, less a bias: p is first moved
//! along its normal by about two texels and compared with a tolerance of
//! two texels' depth, which keeps surfaces from shadowing themselves
//! ("acne") without detaching shadows from their casters.

use glam::{Vec3, Vec4};

use super::mesh::RasterMesh;
use super::setup::{self, Projection, SUBPIXEL};
use super::tile::{Paint, TileRaster, TriangleId};
use crate::light::{LightSample, Source};
use crate::scene::{Camera, Scene};
use crate::shade::{RayCount, Surface, Visibility};

/// One view of the light: its projection and the nearest 1/w per texel.
#[derive(Clone, Debug)]
struct View {
    projection: Projection,
    /// Per texel, 1/w of the nearest surface (0: none).
    depth: Vec<f32>,
    /// The world size of a texel at distance 1 along the view.
    texel: f32,
}

/// The shadow map of one light.
#[derive(Clone, Debug)]
pub struct ShadowMap {
    views: Vec<View>,
    /// Where the light is (point, spot) or where its far camera is
    /// (directional), for choosing a cube face.
    origin: Vec3,
    size: u32,
}

/// V by each light's shadow map, where it has one (`shadows = true`);
/// V = 1 for the others. Indexed like the scene's lights.
#[derive(Clone, Copy, Debug)]
pub struct ShadowMaps<'a>(pub &'a [Option<ShadowMap>]);

impl Visibility for ShadowMaps<'_> {
    const TRACED: bool = false;

    fn visible(
        &self,
        _: &Scene,
        s: &Surface,
        light: usize,
        _: &LightSample,
        _: &mut RayCount,
    ) -> bool {
        self.0[light]
            .as_ref()
            .is_none_or(|m| m.visible(s.it.p, s.ng))
    }
}

impl ShadowMap {
    /// The map of `light` over `mesh` (`radius` and `centre` bound the
    /// scene); `None` for lights that cast no mapped shadows.
    pub fn new(
        light: &Source,
        mesh: &RasterMesh,
        centre: Vec3,
        radius: f32,
        size: u32,
    ) -> Option<Self> {
        let radius = radius.max(1e-6);
        let near = 1e-4 * radius;
        let view = |eye: Vec3, forward: Vec3, fov: f32, near: f32| {
            let up = if forward.y.abs() > 0.9 {
                Vec3::Z
            } else {
                Vec3::Y
            };
            let cam = Camera::new(eye, eye + forward, up, fov, size, size).ok()?;
            Some(render(mesh, Projection::new(&cam, near), fov, size))
        };
        let (views, origin) = match light {
            Source::Spot(s) => {
                let fov = (2.0 * s.cos_outer.acos().to_degrees() + 2.0).min(170.0);
                (vec![view(s.position, s.direction, fov, near)?], s.position)
            }
            Source::Point(p) => {
                let faces = [Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z];
                let views = faces
                    .iter()
                    .map(|&f| view(p.position, f, 92.0, near))
                    .collect::<Option<Vec<_>>>()?;
                (views, p.position)
            }
            Source::Directional(d) => {
                let distance = 100.0 * radius;
                let eye = centre - distance * d.direction;
                let fov = 2.0 * (radius / distance).atan().to_degrees() * 1.02;
                (
                    vec![view(eye, d.direction, fov, distance - 1.5 * radius)?],
                    eye,
                )
            }
            Source::Area(_) | Source::Environment(_) => return None,
        };
        Some(Self {
            views,
            origin,
            size,
        })
    }

    /// V at world point `p` with unit normal `n` (facing the light).
    pub fn visible(&self, p: Vec3, n: Vec3) -> bool {
        let view = if self.views.len() == 6 {
            // The cube face of the dominant axis of p − light.
            let d = p - self.origin;
            let a = d.abs();
            let k = if a.x >= a.y && a.x >= a.z {
                0
            } else if a.y >= a.z {
                2
            } else {
                4
            };
            let negative = [d.x, d.y, d.z][k / 2] < 0.0;
            &self.views[k + negative as usize]
        } else {
            &self.views[0]
        };
        let w = view.projection.clip(p).z;
        if w <= 0.0 {
            return true;
        }
        // Normal offset, then the lookup with a depth tolerance.
        let texel = view.texel * w;
        let c: Vec4 = view.projection.clip(p + 2.0 * texel * n);
        if c.z <= 0.0 {
            return true;
        }
        let size = self.size as f32;
        let x = 0.5 * size * (1.0 + c.x / c.z);
        let y = 0.5 * size * (1.0 - c.y / c.z);
        if !(x >= 0.0 && y >= 0.0 && x < size && y < size) {
            return true;
        }
        let stored = view.depth[y as usize * self.size as usize + x as usize];
        if stored == 0.0 {
            return true;
        }
        1.0 / stored >= c.z - 2.0 * texel
    }
}

/// The depth map of `mesh` seen through `projection`.
fn render(mesh: &RasterMesh, projection: Projection, fov: f32, size: u32) -> View {
    let mut raster = TileRaster::new(size, &[(SUBPIXEL / 2, SUBPIXEL / 2)]);
    raster.clear(size, size, true);
    let (mut tris, mut table) = (Vec::new(), Vec::new());
    for (id, t) in mesh.triangles.iter().enumerate() {
        let c = t.map(|v| projection.clip(mesh.positions[v as usize]));
        let v = c.map(|c| projection.vertex(c));
        setup::setup(
            &projection,
            v,
            || c,
            id as u32,
            false,
            &mut tris,
            &mut table,
        );
    }
    for (id, t) in tris.iter().enumerate() {
        raster.draw(t, Paint::Id(id as TriangleId), 0, 0);
    }
    View {
        projection,
        depth: raster.depths(),
        texel: 2.0 * (0.5 * fov.to_radians()).tan() / size as f32,
    }
}

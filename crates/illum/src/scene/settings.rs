//! The `[render]` table: which renderer, how many samples, and the settings
//! of the ray tracers and of the rasterizer. Data only: the renderers read
//! it, it knows none of them.

use crate::sampling::SamplerKind;
use crate::spectrum::Spectrum;

/// The renderers a scene can ask for.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, strum::EnumString, strum::VariantNames, strum::IntoStaticStr,
)]
#[strum(serialize_all = "kebab-case")]
pub enum RendererKind {
    /// Local illumination with shadow rays (`trace::direct`).
    Direct,
    /// The software rasterizer: flat, Gouraud or Phong shading (`raster`).
    Raster,
    /// Global illumination by path tracing (`trace::path`).
    Path,
}

/// How the rasterizer shades a polygon.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, strum::EnumString, strum::VariantNames, strum::IntoStaticStr,
)]
#[strum(serialize_all = "kebab-case")]
pub enum ShadingMode {
    Flat,
    Gouraud,
    Phong,
}

/// How the rasterizer interpolates attributes across a triangle.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, strum::EnumString, strum::VariantNames, strum::IntoStaticStr,
)]
#[strum(serialize_all = "kebab-case")]
pub enum Interpolation {
    /// Perspective-correct: linear in world space.
    Perspective,
    /// Linear in screen space (affine), the classic artifact.
    Screen,
}

/// The `[render]` table: the settings every renderer reads, then the ray
/// tracers' and the rasterizer's own.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderSettings {
    pub renderer: RendererKind,
    /// Samples per pixel.
    pub spp: u32,
    pub seed: u64,
    /// How the numbers after the pixel position are drawn.
    pub sampler: SamplerKind,
    /// Where to write the image, relative to the working directory.
    pub output: Option<std::path::PathBuf>,
    /// Render at sampled wavelengths instead of in RGB (`crate::spectral`).
    pub spectral: bool,
    /// Stratified samples per area or environment light (and as many BRDF
    /// samples for multiple importance sampling) at each shaded point.
    pub light_samples: u32,
    /// Combine light and BRDF sampling by multiple importance sampling (the
    /// power heuristic); else sample lights only.
    pub mis: bool,
    pub trace: TraceSettings,
    pub raster: RasterSettings,
}

/// What only the path tracer reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TraceSettings {
    /// Longest path, in segments (1 = emitters seen directly, 2 = direct light).
    pub max_depth: u32,
    /// The path tracer's Russian roulette starts at this many segments.
    pub rr_depth: u32,
}

/// What only the rasterizer reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RasterSettings {
    /// The polygon shading.
    pub shading: ShadingMode,
    /// The attribute interpolation.
    pub interpolation: Interpolation,
    /// Skip triangles facing away from the camera.
    pub cull_backfaces: bool,
    /// How finely spheres and disks are tessellated: [rings, segments].
    pub tessellation: [u32; 2],
    /// Radiance where no surface is seen.
    pub background: Spectrum,
    /// Meshes without vertex normals are smoothed across edges whose faces
    /// meet at less than this angle \[degrees\].
    pub crease_angle: f32,
    /// Shadows of delta lights by shadow mapping.
    pub shadows: bool,
    /// Texels per side of each shadow map.
    pub shadow_map_size: u32,
    /// Clamp Gouraud's vertex colours to [0, 1] before interpolation, as an
    /// 8-bit vertex colour would be (the llvmpipe peer's shader does it; not
    /// a scene key).
    pub clamp_vertex_colours: bool,
}

/// Largest accepted light samples per shaded point.
pub const MAX_LIGHT_SAMPLES: u32 = 4096;

/// Largest accepted samples per pixel.
pub const MAX_SPP: u32 = 1 << 20;

impl Default for RenderSettings {
    fn default() -> Self {
        Self {
            renderer: RendererKind::Direct,
            spp: 16,
            seed: 0,
            sampler: SamplerKind::Independent,
            output: None,
            spectral: false,
            light_samples: 1,
            mis: true,
            trace: TraceSettings::default(),
            raster: RasterSettings::default(),
        }
    }
}

impl Default for TraceSettings {
    fn default() -> Self {
        Self {
            max_depth: 8,
            rr_depth: 5,
        }
    }
}

impl Default for RasterSettings {
    fn default() -> Self {
        Self {
            shading: ShadingMode::Phong,
            interpolation: Interpolation::Perspective,
            cull_backfaces: false,
            tessellation: [48, 96],
            background: Spectrum::BLACK,
            crease_angle: 60.0,
            shadows: false,
            shadow_map_size: 1024,
            clamp_vertex_colours: false,
        }
    }
}

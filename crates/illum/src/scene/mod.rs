//! Scenes: camera, render settings, materials, lights and geometry, and
//! their loading from TOML scene files (`docs/scene-format.md`).

mod camera;
mod material;
mod obj;
mod parse;
mod reader;
mod settings;
mod values;

use std::path::Path;

pub use camera::{Camera, MAX_PIXELS, MAX_SIDE, check_resolution};
pub use material::MATERIAL;
pub use obj::{MAX_MESH_TRIANGLES, load_obj, parse_obj};
pub use settings::{
    Interpolation, MAX_LIGHT_SAMPLES, MAX_SPP, RasterSettings, RenderSettings, RendererKind,
    ShadingMode, TraceSettings,
};

use glam::Vec3;

use crate::accel::{Bvh, Primitive, Shape};
use crate::brdf::Model;
use crate::error::{Error, Result};
use crate::files::{read_input, read_text};
use crate::geometry::{Disk, Mesh, Ray, Sphere, TriangleRef, barycentric_point, gamma};
use crate::light::{AmbientLight, AreaLight, Emitter, Source};
use crate::spectrum::Spectrum;

/// A named material: a lighting model and an emitted radiance.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    pub name: String,
    pub model: Model,
    /// Radiance L_e [W/(m² sr)] emitted from the front side.
    pub emission: Spectrum,
    /// Whether the surface reflects on both sides (else it is black from
    /// behind, as Mitsuba's BSDFs are).
    pub two_sided: bool,
}

/// One shape of the scene, in world space.
#[derive(Clone, Debug, PartialEq)]
pub enum Geometry {
    Mesh(Mesh),
    Sphere(Sphere),
    Disk(Disk),
}

/// A shape with its material.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    pub geometry: Geometry,
    pub material: u32,
}

/// The point a ray hit, with what shading needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interaction {
    pub p: Vec3,
    /// Bound on the absolute error of each component of `p`.
    pub p_error: Vec3,
    /// Geometric unit normal, as authored (front side).
    pub ng: Vec3,
    /// Shading unit normal (interpolated vertex normals), same side as `ng`.
    pub ns: Vec3,
    pub material: u32,
    /// The object hit (an index into [`Scene::objects`]).
    pub object: u32,
    /// The triangle hit, which a ray leaving this point need not test
    /// (`TriangleRef::NONE` on a sphere or a disk).
    pub triangle: TriangleRef,
    pub t: f32,
}

/// Everything a renderer needs.
#[derive(Clone, Debug)]
pub struct Scene {
    pub camera: Camera,
    pub settings: RenderSettings,
    pub materials: Vec<Material>,
    pub lights: Vec<Source>,
    pub ambient: AmbientLight,
    pub objects: Vec<Object>,
    /// For each object, the area light it is (an index into `lights`), if
    /// its material emits.
    pub emitters: Vec<Option<u32>>,
    /// The environment light, if any (an index into `lights`).
    pub environment: Option<u32>,
    pub bvh: Bvh,
    /// The unit face normals of the mesh objects' triangles, object after
    /// object, and where each object's begin: computed once, not at every
    /// hit (where their square root and division would lie on the path's
    /// chain of dependent work).
    face_normals: Vec<Vec3>,
    first_face: Vec<u32>,
}

impl Scene {
    /// A hash of everything that decides the image: the camera, the render
    /// settings (but the output path), the materials, lights and objects
    /// (64-bit FNV-1a of their debug form, which prints every number so
    /// that it reads back exactly). A checkpoint records it, so that a
    /// resume or a merge can refuse the parts of another render.
    pub fn fingerprint(&self) -> u64 {
        use std::fmt::Write as _;
        let mut h = crate::hash::Fnv1a::default();
        let settings = RenderSettings {
            output: None,
            ..self.settings.clone()
        };
        // Writing to a hash cannot fail.
        let _ = write!(
            h,
            "{:?}{settings:?}{:?}{:?}{:?}{:?}",
            self.camera, self.materials, self.lights, self.ambient, self.objects
        );
        h.0
    }
}

/// The built-in default scene, shown by `illum render` without a file.
pub const DEFAULT_SCENE: &str = include_str!("../../../../scenes/default.toml");
/// Files the default scene refers to, embedded in the binary.
const DEFAULT_FILES: &[(&str, &[u8])] = &[(
    "meshes/vase.obj",
    include_bytes!("../../../../scenes/meshes/vase.obj"),
)];

/// Loads a scene file. Meshes are found relative to the file's folder.
pub fn load(path: &Path) -> Result<Scene> {
    let text = read_text(path)?;
    let dir = path.parent().unwrap_or(Path::new("."));
    parse::parse(&text, path, &|rel| {
        let p = dir.join(rel);
        read_input(&p).map_err(|e| format!("cannot open {}: {e}", p.display()))
    })
}

/// The built-in default scene.
pub fn default_scene() -> Result<Scene> {
    parse::parse(
        DEFAULT_SCENE,
        Path::new("<built-in default scene>"),
        &|rel| {
            let (_, bytes) = DEFAULT_FILES
                .iter()
                .find(|(name, _)| Path::new(name) == rel)
                .ok_or_else(|| format!("no built-in file {}", rel.display()))?;
            Ok(bytes.to_vec())
        },
    )
}

/// Reads the bytes of a file a scene refers to (an OBJ mesh, an environment
/// map) by its path as written in the scene; the error is a message.
pub type ReadFile<'a> = &'a dyn Fn(&Path) -> Result<Vec<u8>, String>;

/// Parses scene text; `file` names it in errors, `read_file` reads the
/// files it refers to.
pub fn parse_str(text: &str, file: &Path, read_file: ReadFile) -> Result<Scene> {
    parse::parse(text, file, read_file)
}

/// The name of an inline material that gives none ([`parse_material`]).
pub const INLINE_MATERIAL: &str = "(inline)";

/// Reads one material from the keys of a `[[material]]` table written
/// inline, e.g. `model = "cook-torrance", conductor = "Cu", roughness = 0.2`
/// (braces optional; `name` optional, [`INLINE_MATERIAL`] if not given). `origin`
/// names it in errors, whose columns count from the start of the snippet.
pub fn parse_material(snippet: &str, origin: &Path) -> Result<Material> {
    let body = snippet.trim();
    let body = body
        .strip_prefix('{')
        .and_then(|b| b.strip_suffix('}'))
        .unwrap_or(body);
    // The material, or None if the snippet and `prefix` give no name.
    let read_with = |prefix: &str| -> Result<Option<Material>> {
        let text = format!("{prefix}{body} }}]");
        let shift = |e: Error| match e {
            Error::Scene {
                file,
                line,
                column,
                field,
                message,
            } => Error::Scene {
                file,
                line,
                column: column.saturating_sub(prefix.chars().count()).max(1),
                field: field.replacen("material[0]", "material", 1),
                message,
            },
            e => e,
        };
        let src = reader::SceneText {
            file: origin,
            text: &text,
        };
        let root = src.parse().map_err(shift)?;
        let top = reader::Table::new(&src, String::new(), root.span(), root.get_ref());
        let tables = top
            .require("material")
            .and_then(|f| f.tables())
            .map_err(shift)?;
        let Some(name) = tables[0].get("name") else {
            return Ok(None);
        };
        let name = name.str().map_err(shift)?.to_owned();
        material::material(&tables[0], name)
            .map(Some)
            .map_err(shift)
    };
    match read_with("material = [{ ")? {
        Some(m) => Ok(m),
        None => {
            let prefix = format!("material = [{{ name = \"{INLINE_MATERIAL}\", ");
            Ok(read_with(&prefix)?.expect("named"))
        }
    }
}

impl Scene {
    /// Assembles a scene and builds its BVH over all objects. Every object
    /// with an emitting material becomes an area light, appended to `lights`.
    pub fn new(
        camera: Camera,
        settings: RenderSettings,
        materials: Vec<Material>,
        mut lights: Vec<Source>,
        ambient: AmbientLight,
        objects: Vec<Object>,
    ) -> Self {
        let mut prims = Vec::new();
        for (g, obj) in objects.iter().enumerate() {
            match &obj.geometry {
                Geometry::Mesh(m) => prims.extend((0..m.triangle_count()).map(|i| Primitive {
                    shape: Shape::Triangle(m.triangle(i).into()),
                    geometry: g as u32,
                    index: i as u32,
                })),
                Geometry::Sphere(s) => prims.push(Primitive {
                    shape: Shape::Sphere(*s),
                    geometry: g as u32,
                    index: 0,
                }),
                Geometry::Disk(d) => prims.push(Primitive {
                    shape: Shape::Disk(*d),
                    geometry: g as u32,
                    index: 0,
                }),
            }
        }
        let bvh = Bvh::build(prims);
        let mut face_normals = Vec::new();
        let first_face = objects
            .iter()
            .map(|obj| {
                let first = face_normals.len() as u32;
                if let Geometry::Mesh(m) = &obj.geometry {
                    face_normals.extend((0..m.triangle_count()).map(|i| m.face_normal(i)));
                }
                first
            })
            .collect();
        let emitters = objects
            .iter()
            .map(|obj| {
                let radiance = materials[obj.material as usize].emission;
                if radiance.is_black() {
                    return None;
                }
                let shape = match &obj.geometry {
                    Geometry::Mesh(m) => Emitter::triangles(
                        (0..m.triangle_count()).map(|i| m.triangle(i)).collect(),
                    )?,
                    Geometry::Sphere(s) => Emitter::Sphere(*s),
                    Geometry::Disk(d) => Emitter::Disk(*d),
                };
                lights.push(Source::Area(AreaLight {
                    radiance,
                    shape: std::sync::Arc::new(shape),
                }));
                Some(lights.len() as u32 - 1)
            })
            .collect();
        let radius = match bvh.bounds() {
            b if b.is_empty() => 0.0,
            b => 0.5 * b.extent().length(),
        };
        let mut environment = None;
        for (i, light) in lights.iter_mut().enumerate() {
            if let Source::Environment(e) = light {
                e.scene_radius = radius;
                environment = Some(i as u32);
            }
        }
        Self {
            camera,
            settings,
            materials,
            lights,
            ambient,
            objects,
            emitters,
            environment,
            bvh,
            face_normals,
            first_face,
        }
    }

    /// The closest surface point on the ray with 0 < t < t_max (not on the
    /// triangle the ray leaves, `ray.from`).
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Interaction> {
        let hit = self.bvh.intersect(ray, t_max)?;
        let obj = &self.objects[hit.geometry as usize];
        // The hit point is recomputed from the surface (not o + t·d, whose
        // error grows with the distance travelled), with a bound on its error.
        let (p, p_error, ng, ns, triangle) = match &obj.geometry {
            Geometry::Mesh(m) => {
                let i = hit.index as usize;
                let (p, p_error) = barycentric_point(m.triangle(i), hit.b);
                let ng = self.face_normals[self.first_face[hit.geometry as usize] as usize + i];
                let ns = m.shading_normal(i, hit.b, ng);
                let ns = if ns.dot(ng) < 0.0 { -ns } else { ns };
                (p, p_error, ng, ns, hit.triangle())
            }
            Geometry::Sphere(s) => {
                let n = s.normal_at(ray.at(hit.t)).normalize();
                let p = s.center + s.radius * n;
                (p, gamma(5) * p.abs(), n, n, TriangleRef::NONE)
            }
            Geometry::Disk(d) => {
                // Back onto the plane: remove the error of o + t·d along n.
                let p = ray.at(hit.t);
                let p = p - (p - d.center).dot(d.normal) * d.normal;
                let p_error = gamma(6) * (p.abs() + d.center.abs());
                (p, p_error, d.normal, d.normal, TriangleRef::NONE)
            }
        };
        Some(Interaction {
            p,
            p_error,
            ng,
            ns,
            material: obj.material,
            object: hit.geometry,
            triangle,
            t: hit.t,
        })
    }

    /// Whether anything blocks the segment o + t·d, 0 < t < t_max (but the
    /// triangle the ray leaves, `ray.from`).
    #[inline]
    pub fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        self.bvh.occluded(ray, t_max)
    }

    pub fn triangle_count(&self) -> usize {
        self.objects
            .iter()
            .map(|o| match &o.geometry {
                Geometry::Mesh(m) => m.triangle_count(),
                Geometry::Sphere(_) | Geometry::Disk(_) => 0,
            })
            .sum()
    }
}

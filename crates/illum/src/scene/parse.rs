//! The TOML scene format, key by key (documented in `docs/scene-format.md`).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use glam::Vec3;
use strum::VariantNames;

use super::ReadFile;
use super::obj::parse_obj;
use super::reader::{EXTENT, EXTENT_RULE, Field, SceneText, Table};
use super::values::{locate, read};
use super::{
    Camera, Geometry, MAX_LIGHT_SAMPLES, MAX_SPP, Object, RenderSettings, RendererKind, Scene,
};
use crate::error::Result;
use crate::film::decode_image;
use crate::geometry::{DET_MIN, Disk, Mesh, Sphere, Transform};
use crate::light::{AmbientLight, Declared, LIGHTS, Source as LightSource, light_spec};

pub(super) fn parse(text: &str, file: &Path, read_file: ReadFile) -> Result<Scene> {
    let src = SceneText { file, text };
    let root = src.parse()?;
    let top = Table::new(&src, String::new(), root.span(), root.get_ref());
    top.only(&["camera", "render", "material", "light", "shape"])?;

    let camera = camera(&top.require("camera")?.table()?)?;
    let settings = match top.get("render") {
        Some(f) => render(&f.table()?)?,
        None => RenderSettings::default(),
    };
    let mut materials = Vec::new();
    let mut by_name = HashMap::new();
    for t in list(&top, "material")? {
        let name_field = t.require("name")?;
        let name = name_field.str()?.to_owned();
        let m = super::material::material(&t, name.clone())?;
        if by_name
            .insert(name.clone(), materials.len() as u32)
            .is_some()
        {
            return Err(name_field.error(format!("a material named `{name}` is defined twice")));
        }
        materials.push(m);
    }
    let mut lights = Vec::new();
    let mut ambient = AmbientLight::default();
    let mut environment = None;
    for t in list(&top, "light")? {
        match light(&t, read_file)? {
            Declared::Source(l) => {
                if matches!(l, LightSource::Environment(_)) {
                    if environment.is_some() {
                        return Err(t
                            .require("type")?
                            .error("a scene has at most one environment light"));
                    }
                    environment = Some(());
                }
                lights.push(l)
            }
            Declared::Ambient(a) => ambient.intensity += a.intensity,
        }
    }
    let mut objects = Vec::new();
    for t in list(&top, "shape")? {
        objects.push(shape(&t, &by_name, read_file)?);
    }
    Ok(Scene::new(
        camera, settings, materials, lights, ambient, objects,
    ))
}

/// An optional array of tables `[[key]]`.
fn list<'a>(top: &Table<'a>, key: &str) -> Result<Vec<Table<'a>>> {
    top.get(key).map_or(Ok(Vec::new()), |f| f.tables())
}

fn camera(t: &Table) -> Result<Camera> {
    t.only(&["eye", "look_at", "up", "fov", "resolution"])?;
    let eye = t.require("eye")?.vec3()?;
    let look_at_field = t.require("look_at")?;
    let look_at = look_at_field.vec3()?;
    if (look_at - eye).length() == 0.0 {
        return Err(look_at_field.error("must differ from camera.eye"));
    }
    let up = match t.get("up") {
        Some(f) => {
            let up = f.vec3()?;
            if (look_at - eye).cross(up).length() == 0.0 {
                return Err(f.error("must not be zero or parallel to the viewing direction"));
            }
            up
        }
        None => Vec3::Y,
    };
    let fov = match t.get("fov") {
        Some(f) => f.number_where(
            |x| x > 0.0 && x < 180.0,
            "the vertical field of view must be in (0, 180) degrees",
        )?,
        None => 40.0,
    };
    let (width, height) = match t.get("resolution") {
        Some(f) => {
            let r = resolution(&f)?;
            super::check_resolution(r.0, r.1).map_err(|m| f.error(m))?;
            r
        }
        None => (640, 480),
    };
    Camera::new(eye, look_at, up, fov, width, height)
        .map_err(|e| t.src.error(t.span.clone(), &t.path, e.to_string()))
}

fn resolution(f: &Field) -> Result<(u32, u32)> {
    let a = f.array()?;
    if a.len() != 2 {
        return Err(f.error(format!(
            "expected [width, height], found {} values",
            a.len()
        )));
    }
    let side = |v| {
        let e = Field {
            src: f.src,
            path: f.path.clone(),
            value: v,
        };
        e.integer(1, super::MAX_SIDE as i64).map(|x| x as u32)
    };
    Ok((side(&a[0])?, side(&a[1])?))
}

fn render(t: &Table) -> Result<RenderSettings> {
    t.only(&[
        "renderer",
        "spp",
        "seed",
        "max_depth",
        "rr_depth",
        "sampler",
        "output",
        "spectral",
        "light_samples",
        "mis",
        "shading",
        "interpolation",
        "cull_backfaces",
        "tessellation",
        "background",
        "crease_angle",
        "shadows",
        "shadow_map_size",
    ])?;
    let mut s = RenderSettings::default();
    if let Some(f) = t.get("renderer") {
        s.renderer = named(&f, "renderer")?;
    }
    if let Some(f) = t.get("spp") {
        s.spp = f.integer(1, MAX_SPP as i64)? as u32;
    }
    if let Some(f) = t.get("seed") {
        s.seed = f.integer(0, i64::MAX)? as u64;
    }
    if let Some(f) = t.get("max_depth") {
        s.trace.max_depth = f.integer(1, 1024)? as u32;
    }
    if let Some(f) = t.get("sampler") {
        s.sampler = named(&f, "sampler")?;
    }
    if let Some(f) = t.get("rr_depth") {
        s.trace.rr_depth = f.integer(1, 1024)? as u32;
    }
    if let Some(f) = t.get("spectral") {
        s.spectral = f.bool()?;
        if s.spectral && s.renderer == RendererKind::Raster {
            return Err(f.error("spectral rendering is not available with the raster renderer"));
        }
    }
    if let Some(f) = t.get("light_samples") {
        s.light_samples = f.integer(1, MAX_LIGHT_SAMPLES as i64)? as u32;
    }
    if let Some(f) = t.get("mis") {
        s.mis = f.bool()?;
    }
    if let Some(f) = t.get("shading") {
        s.raster.shading = named(&f, "shading")?;
    }
    if let Some(f) = t.get("interpolation") {
        s.raster.interpolation = named(&f, "interpolation")?;
    }
    if let Some(f) = t.get("cull_backfaces") {
        s.raster.cull_backfaces = f.bool()?;
    }
    if let Some(f) = t.get("tessellation") {
        let [rings, segments] = f.numbers::<2>()?;
        let ok = |v: f32, lo: f32| v.fract() == 0.0 && (lo..=4096.0).contains(&v);
        if !(ok(rings, 2.0) && ok(segments, 3.0)) {
            return Err(f.error("[rings, segments] must be integers in 2..=4096 and 3..=4096"));
        }
        s.raster.tessellation = [rings as u32, segments as u32];
    }
    if let Some(f) = t.get("background") {
        s.raster.background = f.color(None)?;
    }
    if let Some(f) = t.get("shadows") {
        s.raster.shadows = f.bool()?;
    }
    if let Some(f) = t.get("shadow_map_size") {
        s.raster.shadow_map_size = f.integer(16, 8192)? as u32;
    }
    if let Some(f) = t.get("crease_angle") {
        s.raster.crease_angle = f.number_where(
            |a| (0.0..=180.0).contains(&a),
            "the crease angle must be in [0, 180] degrees",
        )?;
    }
    if let Some(f) = t.get("output") {
        let out = f.str()?;
        if out.is_empty() {
            return Err(f.error("must not be empty"));
        }
        s.output = Some(PathBuf::from(out));
    }
    Ok(s)
}

/// A string field naming one of `names`.
fn named<T: FromStr + VariantNames>(f: &Field, what: &str) -> Result<T> {
    let name = f.str()?;
    name.parse().map_err(|_| {
        f.error(format!(
            "unknown {what} `{name}`; expected one of: {}",
            T::VARIANTS.join(", ")
        ))
    })
}

/// A `[[light]]` table, read by its type's spec ([`crate::light::LIGHTS`]).
fn light(t: &Table, read_file: ReadFile) -> Result<Declared> {
    let kind = t.require("type")?;
    let name = kind.str()?;
    let spec = light_spec(name).ok_or_else(|| {
        kind.error(format!(
            "unknown light type `{name}`; expected one of: {}",
            LIGHTS
                .iter()
                .map(|l| l.spec.name)
                .collect::<Vec<_>>()
                .join(", ")
        ))
    })?;
    let keys: Vec<&str> = std::iter::once("type")
        .chain(spec.spec.params.iter().map(|p| p.name))
        .collect();
    t.only(&keys)?;
    let values = read(t, spec.spec)?;
    let load = |rel: &str| {
        let rel = Path::new(rel);
        read_file(rel).and_then(|bytes| decode_image(&bytes, rel))
    };
    (spec.build)(&values, &load).map_err(|e| locate(t, e))
}

/// A non-zero vector, normalized.
fn unit(f: &Field) -> Result<Vec3> {
    f.vec3()?
        .try_normalize()
        .ok_or_else(|| f.error("must not be the zero vector"))
}

fn shape(t: &Table, materials: &HashMap<String, u32>, read_file: ReadFile) -> Result<Object> {
    let kind = t.require("type")?;
    let material_field = t.require("material")?;
    let material_name = material_field.str()?;
    let material = *materials.get(material_name).ok_or_else(|| {
        let mut known: Vec<&str> = materials.keys().map(String::as_str).collect();
        known.sort_unstable();
        material_field.error(format!(
            "no material named `{material_name}` (defined: {})",
            known.join(", ")
        ))
    })?;
    let transform_field = t.get("transform");
    let transform = match &transform_field {
        Some(f) => transform(&f.table()?)?,
        None => Transform::IDENTITY,
    };
    let radius_in_range = |x: f64| (RADIUS_MIN..=EXTENT).contains(&x);
    let uniform_scale = || {
        transform.uniform_scale().ok_or_else(|| {
            transform_field
                .as_ref()
                .expect("non-identity")
                .error("this shape takes only uniform scale")
        })
    };
    let geometry = match kind.str()? {
        "sphere" => {
            t.only(&["type", "material", "transform", "center", "radius"])?;
            let center = t.get("center").map_or(Ok(Vec3::ZERO), |f| f.vec3())?;
            let radius = t
                .require("radius")?
                .number_where(radius_in_range, RADIUS_RULE)?;
            Geometry::Sphere(Sphere {
                center: transform.point(center),
                radius: radius * uniform_scale()?,
            })
        }
        "disk" => {
            t.only(&[
                "type",
                "material",
                "transform",
                "center",
                "normal",
                "radius",
            ])?;
            let center = t.get("center").map_or(Ok(Vec3::ZERO), |f| f.vec3())?;
            let normal = unit(&t.require("normal")?)?;
            let radius = t
                .require("radius")?
                .number_where(radius_in_range, RADIUS_RULE)?;
            Geometry::Disk(Disk {
                center: transform.point(center),
                normal: transform.normal(normal),
                radius: radius * uniform_scale()?,
            })
        }
        "quad" => {
            t.only(&["type", "material", "transform", "corner", "u", "v"])?;
            let corner = t.require("corner")?.vec3()?;
            let u = t.require("u")?.vec3()?;
            let v_field = t.require("v")?;
            let v = v_field.vec3()?;
            if u.cross(v).length() == 0.0 {
                return Err(v_field.error(
                    "the edges u and v must span a parallelogram (not parallel, not zero)",
                ));
            }
            Geometry::Mesh(Mesh::quad(corner, u, v).transformed(&transform))
        }
        "box" => {
            t.only(&["type", "material", "transform", "min", "max"])?;
            let min = t.require("min")?.vec3()?;
            let max_field = t.require("max")?;
            let max = max_field.vec3()?;
            if !(max.cmpgt(min).all()) {
                return Err(max_field.error("each component of max must exceed that of min"));
            }
            Geometry::Mesh(Mesh::cuboid(min, max).transformed(&transform))
        }
        "mesh" => {
            t.only(&["type", "material", "transform", "file"])?;
            let file_field = t.require("file")?;
            let rel = Path::new(file_field.str()?);
            let mesh = read_file(rel)
                .and_then(|bytes| parse_obj(&bytes).map_err(|e| format!("{}: {e}", rel.display())))
                .map_err(|e| file_field.error(e))?;
            Geometry::Mesh(mesh.transformed(&transform))
        }
        other => {
            return Err(kind.error(format!(
                "unknown shape type `{other}`; expected one of: sphere, disk, quad, box, mesh"
            )));
        }
    };
    within_extent(t, &geometry)?;
    Ok(Object { geometry, material })
}

/// `geometry`, placed in the world, within ±[`EXTENT`] and of a radius whose
/// square is a normal f32 (so that no intersection test overflows, and no
/// sphere shrinks to a point). Reported at the transform if there is one,
/// else at the value that sets it.
fn within_extent(t: &Table, geometry: &Geometry) -> Result<()> {
    let at = |keys: &[&str], message: String| match std::iter::once(&"transform")
        .chain(keys)
        .find_map(|k| t.get(k))
    {
        Some(f) => f.error(message),
        None => t.src.error(t.span.clone(), &t.path, message),
    };
    let reach = |p: Vec3| p.abs().max_element();
    let (centre, radius) = match geometry {
        Geometry::Sphere(s) => (reach(s.center), Some(s.radius)),
        Geometry::Disk(d) => (reach(d.center), Some(d.radius)),
        Geometry::Mesh(m) => (
            m.positions.iter().copied().map(reach).fold(0.0, f32::max),
            None,
        ),
    };
    if let Some(r) = radius.filter(|&r| !(RADIUS_MIN..=EXTENT).contains(&(r as f64))) {
        return Err(at(
            &["radius"],
            format!("the radius in the world is {r:e}: {RADIUS_RULE}"),
        ));
    }
    let reach = centre + radius.unwrap_or(0.0);
    if !(..=EXTENT).contains(&(reach as f64)) {
        return Err(at(
            &["center", "corner", "min", "file"],
            format!(
                "the shape reaches {reach:e} from the origin, beyond ±{EXTENT:e}: {EXTENT_RULE}"
            ),
        ));
    }
    Ok(())
}

/// The smallest radius of a sphere or disk: its square is still a normal f32.
const RADIUS_MIN: f64 = 1e-18;
const RADIUS_RULE: &str = "the radius must be in [1e-18, 1e18]";

fn transform(t: &Table) -> Result<Transform> {
    t.only(&["translate", "rotate", "scale"])?;
    let translate = t.get("translate").map_or(Ok(Vec3::ZERO), |f| f.vec3())?;
    let rotate = t.get("rotate").map_or(Ok(Vec3::ZERO), |f| f.vec3())?;
    let scale_field = t.get("scale");
    let scale = match &scale_field {
        Some(f) => match f.value.get_ref() {
            toml::de::DeValue::Array(_) => f.vec3()?,
            _ => Vec3::splat(f.number()? as f32),
        },
        None => Vec3::ONE,
    };
    // The determinant of T·R·S is sx·sy·sz: within these bounds the matrix
    // and its inverse are finite f32s.
    let det = scale.as_dvec3().element_product().abs();
    if let Some(f) = scale_field.filter(|_| !(DET_MIN as f64..=1e36).contains(&det)) {
        return Err(f.error(format!(
            "|sx·sy·sz| = {:e} is out of range: it must be in [{DET_MIN:e}, 1e36], so that the transform is invertible",
            det as f32
        )));
    }
    Transform::from_trs(translate, rotate, scale).ok_or_else(|| {
        t.src
            .error(t.span.clone(), &t.path, "the transform is not invertible")
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::Brdf;
    use crate::error::Error;
    use crate::spectrum::Spectrum;

    const VALID: &str = r#"# a small valid scene
[camera]
eye = [0, 1, 5]
look_at = [0, 1, 0]
fov = 30
resolution = [64, 32]

[render]
spp = 4
seed = 7
max_depth = 3
output = "x.exr"

[[material]]
name = "grey"
model = "lambert"
reflectance = 0.5

[[material]]
name = "lamp"
model = "lambert"
reflectance = [0.1, 0.2, 0.3]
emission = [4, 5, 6]

[[light]]
type = "point"
position = [1, 2, 3]
intensity = [10, 20, 30]

[[light]]
type = "ambient"
intensity = 0.25

[[shape]]
type = "sphere"
center = [0, 1, 0]
radius = 0.5
material = "grey"
transform = { translate = [1, 0, 0], scale = 2 }

[[shape]]
type = "quad"
corner = [-1, 0, -1]
u = [2, 0, 0]
v = [0, 0, 2]
material = "lamp"

[[shape]]
type = "box"
min = [0, 0, 0]
max = [1, 2, 3]
material = "grey"
transform = { rotate = [0, 90, 0] }

[[shape]]
type = "mesh"
file = "tri.obj"
material = "grey"
"#;

    fn load(text: &str) -> Result<Scene> {
        parse(text, Path::new("scene.toml"), &|p| {
            if p == Path::new("tri.obj") {
                Ok(b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n".to_vec())
            } else {
                Err(format!(
                    "cannot open {}: No such file or directory",
                    p.display()
                ))
            }
        })
    }

    /// The scene with one line replaced (1-based), and the error it gives.
    fn error_with(line: usize, replacement: &str) -> (usize, usize, String, String) {
        let mut lines: Vec<&str> = VALID.lines().collect();
        lines[line - 1] = replacement;
        match load(&(lines.join("\n") + "\n")) {
            Err(Error::Scene {
                file,
                line,
                column,
                field,
                message,
            }) => {
                assert_eq!(file, Path::new("scene.toml"));
                (line, column, field, message)
            }
            Err(e) => panic!("not a scene error: {e}"),
            Ok(_) => panic!("line {line} = {replacement:?} was accepted"),
        }
    }

    #[test]
    fn a_valid_scene_reads_as_written() {
        let s = load(VALID).unwrap();
        assert_eq!((s.camera.width, s.camera.height), (64, 32));
        assert_eq!(s.camera.fov_deg, 30.0);
        assert_eq!(
            (s.settings.spp, s.settings.seed, s.settings.trace.max_depth),
            (4, 7, 3)
        );
        assert_eq!(s.settings.output.as_deref(), Some(Path::new("x.exr")));
        assert_eq!(s.materials.len(), 2);
        assert_eq!(s.materials[1].emission, Spectrum::new(4.0, 5.0, 6.0));
        assert_eq!(
            s.materials[0].model.ambient_reflectance(),
            Spectrum::gray(0.5)
        );
        // The point light, then the emitting shape as an area light.
        assert_eq!(s.lights.len(), 2);
        assert!(matches!(s.lights[1], LightSource::Area(_)));
        assert_eq!(s.ambient.intensity, Spectrum::gray(0.25));
        // Sphere: centre (0,1,0) scaled by 2 then moved by +x: (1, 2, 0), radius 1.
        let Geometry::Sphere(sp) = &s.objects[0].geometry else {
            panic!()
        };
        assert_eq!((sp.center, sp.radius), (Vec3::new(1.0, 2.0, 0.0), 1.0));
        // The box rotated 90° about y: x ∈ [0, 3], z ∈ [−1, 0].
        let Geometry::Mesh(b) = &s.objects[2].geometry else {
            panic!()
        };
        let bb = b.bounds();
        assert!(
            (bb.min - Vec3::new(0.0, 0.0, -1.0)).length() < 1e-5,
            "{bb:?}"
        );
        assert!(
            (bb.max - Vec3::new(3.0, 2.0, 0.0)).length() < 1e-5,
            "{bb:?}"
        );
        assert_eq!(s.triangle_count(), 2 + 12 + 2);
        assert_eq!(s.objects[3].material, 0);
    }

    #[test]
    fn unknown_keys_are_named_with_their_place() {
        let (line, col, field, msg) = error_with(5, "fvo = 30");
        assert_eq!((line, col, field.as_str()), (5, 1, "camera.fvo"));
        assert!(
            msg.contains("unknown field `fvo`") && msg.contains("fov"),
            "{msg}"
        );
        let (line, _, field, _) = error_with(37, "raduis = 0.5");
        assert_eq!((line, field.as_str()), (37, "shape[0].raduis"));
        let (_, _, field, _) = error_with(39, "transform = { translate = [1, 0, 0], sclae = 2 }");
        assert_eq!(field, "shape[0].transform.sclae");
    }

    #[test]
    fn wrong_types_are_named_with_their_place() {
        let (line, col, field, msg) = error_with(5, "fov = \"wide\"");
        assert_eq!((line, col, field.as_str()), (5, 7, "camera.fov"));
        assert_eq!(msg, "expected a number, found a string");
        let (_, _, field, msg) = error_with(9, "spp = 4.5");
        assert_eq!(
            (field.as_str(), msg.as_str()),
            ("render.spp", "expected an integer, found a number")
        );
        let (_, _, field, msg) = error_with(3, "eye = [0, 1]");
        assert_eq!(field, "camera.eye");
        assert!(msg.contains("expected 3 numbers, found 2"), "{msg}");
        let (_, _, field, msg) = error_with(17, "reflectance = \"grey\"");
        assert_eq!(field, "material[0].reflectance");
        assert!(msg.contains("colour"), "{msg}");
    }

    #[test]
    fn missing_required_fields_are_named() {
        let (line, _, field, msg) = error_with(37, "");
        assert_eq!(
            (field.as_str(), msg.as_str()),
            ("shape[0].radius", "missing required field")
        );
        assert_eq!(line, 34, "points at the table");
        let (_, _, field, _) = error_with(15, "");
        assert_eq!(field, "material[0].name");
    }

    #[test]
    fn out_of_range_and_non_finite_values_are_rejected() {
        let cases = [
            (37, "radius = -0.5", "shape[0].radius"),
            (37, "radius = nan", "shape[0].radius"),
            (5, "fov = 180", "camera.fov"),
            (5, "fov = inf", "camera.fov"),
            (6, "resolution = [0, 32]", "camera.resolution"),
            (6, "resolution = [100000, 32]", "camera.resolution"),
            (6, "resolution = [16000, 16000]", "camera.resolution"),
            (9, "spp = 0", "render.spp"),
            (17, "reflectance = 1.5", "material[0].reflectance"),
            (
                17,
                "reflectance = [0.5, -0.1, 0.5]",
                "material[0].reflectance",
            ),
            (23, "emission = [4, nan, 6]", "material[1].emission"),
            (28, "intensity = -1", "light[0].intensity"),
            (4, "look_at = [0, 1, 5]", "camera.look_at"),
            (39, "transform = { scale = 0 }", "shape[0].transform.scale"),
            (
                39,
                "transform = { scale = [1, 2, 1] }",
                "shape[0].transform",
            ),
        ];
        for (line, text, want) in cases {
            let (at, _, field, msg) = error_with(line, text);
            assert_eq!(field, want, "{text}: {msg}");
            assert!(
                at == line || field == "shape[0].transform",
                "{text}: line {at}"
            );
        }
    }

    #[test]
    fn numbers_beyond_f32_are_refused_at_their_value() {
        // Finite as f64: they rendered black or were blamed on another key.
        for (line, replacement, field) in [
            (3, "eye = [0, 1, 1e39]", "camera.eye"),
            (5, "fov = 1e-320", "camera.fov"),
            (37, "radius = 1e308", "shape[0].radius"),
            (37, "radius = 1e-320", "shape[0].radius"),
            (44, "u = [1e39, 0, 0]", "shape[1].u"),
            (
                39,
                "transform = { translate = [1, 0, 0], scale = 1e39 }",
                "shape[0].transform.scale",
            ),
            (28, "intensity = [1e39, 20, 30]", "light[0].intensity"),
        ] {
            refused_at_value(line, replacement, field, "range of f32");
        }
    }

    /// `replacement` on line `line` of VALID is refused at that line, at
    /// `field`, with a message that contains `what`.
    fn refused_at_value(line: usize, replacement: &str, field: &str, what: &str) {
        let (at, _, got, message) = error_with(line, replacement);
        assert_eq!(
            (at, got.as_str()),
            (line, field),
            "{replacement}: {message}"
        );
        assert!(message.contains(what), "{replacement}: {message}");
    }

    #[test]
    fn scenes_beyond_the_extent_of_f32_squares_are_refused() {
        // Their squared distances were ∞ in f32: black images, or another
        // key blamed ("look_at must differ from eye").
        for (line, replacement, field, what) in [
            (3, "eye = [0, 1, 3e20]", "camera.eye", "beyond ±1e18"),
            (
                43,
                "corner = [-1, 0, -2e18]",
                "shape[1].corner",
                "beyond ±1e18",
            ),
            (37, "radius = 1e20", "shape[0].radius", "[1e-18, 1e18]"),
            (37, "radius = 1e-30", "shape[0].radius", "[1e-18, 1e18]"),
            (
                39,
                "transform = { scale = [1e-8, 1e-8, 1] }",
                "shape[0].transform.scale",
                "[1e-15, 1e36]",
            ),
            (
                53,
                "transform = { translate = [0, 0, 1e18], scale = 1e11 }",
                "shape[2].transform",
                "reaches 1.00000026e18",
            ),
        ] {
            refused_at_value(line, replacement, field, what);
        }
    }

    #[test]
    fn light_parameters_are_checked() {
        // A minimal scene with one light table starting on line 4.
        let cases = [
            (
                "type = \"point\"\nposition = [0, 1, 0]\nintensity = 1\nattenuation = [0, 0, 0]",
                "light[0].attenuation",
                8,
            ),
            (
                "type = \"directional\"\ndirection = [0, 0, 0]\nirradiance = 1",
                "light[0].direction",
                6,
            ),
            // Finite as f64, not as the f32 the light holds.
            (
                "type = \"point\"\nposition = [0, 1e39, 0]\nintensity = 1",
                "light[0].position",
                6,
            ),
            (
                "type = \"spot\"\nposition = [0, 1, 0]\nlook_at = [0, 0, 0]\nintensity = 1\ninner_angle = 40\nouter_angle = 30",
                "light[0].inner_angle",
                9,
            ),
            (
                "type = \"spot\"\nposition = [0, 1, 0]\nintensity = 1",
                "light[0].direction",
                4,
            ),
            (
                "type = \"spot\"\nposition = [0, 1, 0]\nlook_at = [0, 1, 0]\nintensity = 1",
                "light[0].look_at",
                7,
            ),
            ("type = \"laser\"", "light[0].type", 5),
        ];
        for (light, want, want_line) in cases {
            let text =
                format!("[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n[[light]]\n{light}\n");
            match load(&text) {
                Err(Error::Scene {
                    line,
                    field,
                    message,
                    ..
                }) => {
                    assert_eq!(
                        (field.as_str(), line),
                        (want, want_line),
                        "{light}: {message}"
                    )
                }
                other => panic!("{light}: {other:?}"),
            }
        }
    }

    #[test]
    fn references_and_names_are_checked() {
        let (line, _, field, msg) = error_with(38, "material = \"gold\"");
        assert_eq!((line, field.as_str()), (38, "shape[0].material"));
        assert!(
            msg.contains("no material named `gold`") && msg.contains("grey, lamp"),
            "{msg}"
        );
        let (_, _, field, msg) = error_with(20, "name = \"grey\"");
        assert_eq!(field, "material[1].name");
        assert!(msg.contains("defined twice"), "{msg}");
        let (_, _, field, msg) = error_with(35, "type = \"cone\"");
        assert_eq!(field, "shape[0].type");
        assert!(msg.contains("sphere, disk, quad, box, mesh"), "{msg}");
        let (_, _, field, msg) = error_with(57, "file = \"missing.obj\"");
        assert_eq!(field, "shape[3].file");
        assert!(msg.contains("missing.obj"), "{msg}");
        let (_, _, field, _) = error_with(13, "renderer = \"magic\"");
        assert_eq!(field, "render.renderer");
    }

    #[test]
    fn syntax_errors_have_a_line() {
        let (line, _, field, _) = error_with(5, "fov = = 30");
        assert_eq!((line, field.as_str()), (5, "(syntax)"));
        let e = load("[camera\n").unwrap_err();
        assert!(e.to_string().starts_with("scene.toml:1:"), "{e}");
        let e = load("[render]\nspp = 4\n").unwrap_err();
        assert_eq!(
            e.to_string(),
            "scene.toml:1:1: camera: missing required field"
        );
        // Deep nesting is a syntax error at its place, not a stack overflow.
        for deep in [
            format!("a = {}{}", "[".repeat(100_000), "]".repeat(100_000)),
            format!("a = {}1{}", "{ b = ".repeat(50_000), "}".repeat(50_000)),
        ] {
            let e = load(&deep).unwrap_err().to_string();
            assert!(
                e.starts_with("scene.toml:1:") && e.contains("recursion depth"),
                "{e}"
            );
        }
    }
}

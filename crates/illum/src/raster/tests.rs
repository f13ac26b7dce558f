//! The rasterizer against geometry and closed forms: the fill rule, the
//! depth test, clipping, perspective-correct interpolation, and the three
//! shading methods.

use glam::{Vec2, Vec3, Vec4};

use super::setup::{Projection, ScreenTriangle, setup};
use super::tile::{Paint, TileRaster};
use super::*;
use crate::raster::packet::ShadePoint;
use crate::scene::Interpolation;
use crate::test_support::scene;

const W: u32 = 64;

/// A clip-space point at screen position (x, y) pixels, at depth w.
fn at(x: f32, y: f32, w: f32) -> Vec4 {
    Vec4::new(2.0 * x / W as f32 - 1.0, 1.0 - 2.0 * y / W as f32, 1.0, 0.0) * w
}

fn projection() -> Projection {
    let cam = crate::scene::Camera::new(Vec3::ZERO, -Vec3::Z, Vec3::Y, 90.0, W, W).unwrap();
    Projection::new(&cam, 1e-3)
}

fn screen(c: [Vec4; 3], id: u32) -> Vec<ScreenTriangle> {
    let proj = projection();
    let (mut out, mut table) = (Vec::new(), Vec::new());
    setup(
        &proj,
        c.map(|v| proj.vertex(v)),
        || c,
        id,
        false,
        &mut out,
        &mut table,
    );
    assert!(
        table.is_empty(),
        "the tests' screen triangles need no clipping"
    );
    out
}

/// How many of `tris` cover each pixel centre, each drawn alone.
fn coverage(tris: &[ScreenTriangle]) -> Vec<u32> {
    let mut count = vec![0u32; (W * W) as usize];
    for t in tris {
        let mut r = TileRaster::new(W, &[(128, 128)]);
        r.clear(W, W, true);
        r.draw(t, Paint::Id(0), 0, 0);
        for (i, c) in count.iter_mut().enumerate() {
            *c += r.seen(i).is_some() as u32;
        }
    }
    count
}

/// Whether pixel centre i lies strictly inside (1), outside (0) or on the
/// boundary (None) of the convex polygon `v` (screen pixels, clockwise on
/// the y-down screen), exactly in 1/256 pixel.
fn inside(v: &[Vec2], i: usize) -> Option<u32> {
    let q = |p: Vec2| ((p.x * 256.0).round() as i64, (p.y * 256.0).round() as i64);
    let (px, py) = (
        (i as i64 % W as i64) * 256 + 128,
        (i as i64 / W as i64) * 256 + 128,
    );
    let mut sign = 0i64;
    for k in 0..v.len() {
        let (a, b) = (q(v[k]), q(v[(k + 1) % v.len()]));
        let e = (b.0 - a.0) * (py - a.1) - (b.1 - a.1) * (px - a.0);
        if e == 0 {
            return None;
        }
        if sign != 0 && e.signum() != sign {
            return Some(0);
        }
        sign = e.signum();
    }
    Some(1)
}

#[test]
fn a_quad_of_two_triangles_covers_each_pixel_once() {
    // The diagonal passes through pixel centres: the fill rule decides.
    let v = [
        Vec2::new(2.5, 2.5),
        Vec2::new(60.7, 2.2),
        Vec2::new(60.5, 60.5),
        Vec2::new(1.6, 58.8),
    ];
    let c = v.map(|p| at(p.x, p.y, 2.0));
    let mut tris = screen([c[0], c[1], c[2]], 0);
    tris.extend(screen([c[0], c[2], c[3]], 1));
    let count = coverage(&tris);
    let mut checked = 0;
    for (i, &n) in count.iter().enumerate() {
        assert!(n <= 1, "pixel {i} drawn {n} times");
        if let Some(want) = inside(&v, i) {
            assert_eq!(n, want, "pixel {i}");
            checked += 1;
        }
    }
    assert!(checked > 3000);
}

#[test]
fn a_fan_around_a_vertex_leaves_no_gap_and_no_double_cover() {
    // Twelve triangles around a vertex on a pixel centre, with vertices on
    // a circle (their shared edges pass at all angles, some axis-aligned).
    let centre = Vec2::new(32.5, 32.5);
    let rim: Vec<Vec2> = (0..12)
        .map(|k| {
            let a = std::f32::consts::TAU * k as f32 / 12.0;
            centre + 27.0 * Vec2::new(a.cos(), a.sin())
        })
        .collect();
    let mut tris = Vec::new();
    for k in 0..12 {
        let (a, b) = (rim[k], rim[(k + 1) % 12]);
        tris.extend(screen(
            [
                at(centre.x, centre.y, 1.0),
                at(a.x, a.y, 1.0),
                at(b.x, b.y, 1.0),
            ],
            k as u32,
        ));
    }
    let count = coverage(&tris);
    for (i, &n) in count.iter().enumerate() {
        assert!(n <= 1, "pixel {i} drawn {n} times");
        if let Some(want) = inside(&rim, i) {
            assert_eq!(n, want, "pixel {i}");
        }
    }
    assert_eq!(count[32 * W as usize + 32], 1, "the shared vertex's pixel");
}

#[test]
fn the_nearer_triangle_wins_in_either_order() {
    let near = screen(
        [at(5.0, 5.0, 1.0), at(50.0, 8.0, 1.0), at(20.0, 50.0, 1.0)],
        1,
    );
    let far = screen(
        [at(10.0, 3.0, 3.0), at(60.0, 40.0, 3.0), at(4.0, 60.0, 3.0)],
        2,
    );
    for order in [[&near[0], &far[0]], [&far[0], &near[0]]] {
        let mut r = TileRaster::new(W, &[(128, 128)]);
        r.clear(W, W, true);
        for t in order {
            r.draw(t, Paint::Id(t.triangle), 0, 0);
        }
        // (20, 20) is inside both; (40, 35) only in the far one.
        assert_eq!(r.seen(20 * W as usize + 20), Some(1));
        assert_eq!(r.seen(35 * W as usize + 40), Some(2));
    }
}

/// The world point screen triangle `t` shows at the centre of `pixel` on
/// the scene triangle `p`.
fn point_of(
    t: &ScreenTriangle,
    table: &[[Vec3; 3]],
    pixel: (usize, usize),
    interpolation: Interpolation,
    p: [Vec3; 3],
) -> Vec3 {
    let centre = |v: usize| v as i64 * 256 + 128;
    let positions = p.map(|v| v.to_array());
    let corners = super::corners::Corners::new(0, t, table, interpolation, positions, 0);
    Vec3::from_array(corners.at(centre(pixel.0), centre(pixel.1)))
}

#[test]
fn perspective_correct_interpolation_finds_the_point_the_camera_ray_hits() {
    // A triangle receding steeply from the camera; at a chosen pixel the
    // interpolated world position must be where the pixel's ray meets
    // the triangle's plane.
    let cam = crate::scene::Camera::new(Vec3::ZERO, -Vec3::Z, Vec3::Y, 90.0, W, W).unwrap();
    let proj = Projection::new(&cam, 1e-3);
    let p = [
        Vec3::new(-3.0, -1.0, -1.2),
        Vec3::new(3.0, -1.0, -1.2),
        Vec3::new(0.0, -1.0, -30.0),
    ];
    let (mut tris, mut table) = (Vec::new(), Vec::new());
    let clip = p.map(|v| proj.clip(v));
    setup(
        &proj,
        clip.map(|c| proj.vertex(c)),
        || clip,
        0,
        false,
        &mut tris,
        &mut table,
    );
    let pixel = (40usize, 45usize);
    let ray = cam.ray(Vec2::new(pixel.0 as f32 + 0.5, pixel.1 as f32 + 0.5));
    let t = (-1.0 - ray.o.y) / ray.d.y; // the plane y = −1
    let want = ray.at(t);
    let error = |interpolation| {
        let mut r = TileRaster::new(W, &[(128, 128)]);
        r.clear(W, W, true);
        r.draw(&tris[0], Paint::Id(0), 0, 0);
        assert!(r.seen(pixel.1 * W as usize + pixel.0).is_some(), "covered");
        (point_of(&tris[0], &table, pixel, interpolation, p) - want).length()
    };
    let perspective = error(Interpolation::Perspective);
    assert!(perspective < 1e-3 * want.length(), "{perspective}");
    // Screen-space interpolation misses by a lot on such a slant.
    assert!(
        error(Interpolation::Screen) > 0.1,
        "affine interpolation should be off"
    );
}

fn render(text: &str, shading: ShadingMode) -> Vec<Rgb> {
    let mut s = scene(text);
    s.settings.spp = 1;
    let settings = RasterSettings {
        shading,
        interpolation: Interpolation::Perspective,
        cull_backfaces: false,
        background: Rgb::BLACK,
        clamp_vertex_colours: false,
        shadows: false,
        ..s.settings.raster
    };
    let mut r = Rasterizer::new(
        &s,
        settings,
        s.settings.raster.tessellation[0],
        s.settings.raster.tessellation[1],
    );
    let mut image = vec![Rgb::BLACK; (s.camera.width * s.camera.height) as usize];
    r.frame(&mut image, |l| l);
    image
}

#[test]
fn a_lambert_triangle_under_a_directional_light_looks_the_same_in_every_mode() {
    let text = "[camera]\neye = [0, 2, 4]\nlook_at = [0, 0, 0]\nresolution = [64, 48]\n\
        [[material]]\nname = \"m\"\nmodel = \"lambert\"\nreflectance = 0.6\n\
        [[light]]\ntype = \"directional\"\ndirection = [0.3, -1, -0.2]\nirradiance = 2\n\
        [[light]]\ntype = \"ambient\"\nintensity = 0.1\n\
        [[shape]]\ntype = \"mesh\"\nfile = \"unused\"\nmaterial = \"m\"\n";
    // A mesh shape needs a file: use a quad's first triangle as a quad shape.
    let text = text.replace(
        "type = \"mesh\"\nfile = \"unused\"",
        "type = \"quad\"\ncorner = [-2, 0, 2]\nu = [4, 0, 0]\nv = [0, 0, -4]",
    );
    let flat = render(&text, ShadingMode::Flat);
    let want = {
        let d = Vec3::new(0.3, -1.0, -0.2).normalize();
        0.6 / std::f32::consts::PI * 2.0 * (-d.y) + 0.6 * 0.1
    };
    let lit: Vec<&Rgb> = flat.iter().filter(|p| p.r > 0.0).collect();
    assert!(lit.len() > 500);
    assert!(
        lit.iter().all(|p| (p.r - want).abs() < 1e-5),
        "ρ/π E cos θ + ρ I_a"
    );
    for mode in [ShadingMode::Gouraud, ShadingMode::Phong] {
        let other = render(&text, mode);
        for (a, b) in flat.iter().zip(&other) {
            assert!((a.r - b.r).abs() < 1e-5, "{mode:?}: {a:?} vs {b:?}");
        }
    }
}

#[test]
fn phong_shading_puts_the_highlight_where_r_dot_v_is_one() {
    // A unit sphere with a course-Phong specular lobe, a point light and
    // the eye: the peak is at the surface point whose normal bisects the
    // directions to the light and to the eye (found here by iteration),
    // projected to the image.
    let (eye, light) = (Vec3::new(0.0, 0.0, 4.0), Vec3::new(3.0, 2.0, 3.0));
    let text = |rings: u32, segments: u32| {
        format!(
            "[camera]\neye = [0, 0, 4]\nlook_at = [0, 0, 0]\nfov = 40\nresolution = [96, 96]\n\
             [render]\ntessellation = [{rings}, {segments}]\n\
             [[material]]\nname = \"m\"\nmodel = \"phong\"\ndiffuse = 0\nspecular = 1\nambient = 0\nexponent = 60\n\
             [[light]]\ntype = \"point\"\nposition = [3, 2, 3]\nintensity = 10\n\
             [[shape]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\nmaterial = \"m\"\n"
        )
    };
    let mut n = (eye + light).normalize();
    for _ in 0..100 {
        n = ((light - n).normalize() + (eye - n).normalize()).normalize();
    }
    let cam = scene(&text(8, 16)).camera;
    let (right, up, forward, tan_half) = cam.frame();
    let d = n - eye;
    let px = 48.0 * (1.0 + d.dot(right) / (d.dot(forward) * tan_half));
    let py = 48.0 * (1.0 - d.dot(up) / (d.dot(forward) * tan_half));
    let peak = |img: &[Rgb]| {
        let (i, p) = img
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.r.total_cmp(&b.1.r))
            .unwrap();
        (Vec2::new((i % 96) as f32 + 0.5, (i / 96) as f32 + 0.5), p.r)
    };
    let want = Vec2::new(px, py);
    let (at_phong, max_phong) = peak(&render(&text(64, 128), ShadingMode::Phong));
    assert!(
        (at_phong - want).length() < 1.5,
        "Phong peak at {at_phong}, R·V = 1 at {want}"
    );
    // On a coarse mesh Phong still finds it; Gouraud's highlight is the
    // interpolation of vertex colours, visibly dimmer or displaced.
    let (at_coarse, _) = peak(&render(&text(8, 16), ShadingMode::Phong));
    assert!((at_coarse - want).length() < 2.5, "{at_coarse} vs {want}");
    let (at_gouraud, max_gouraud) = peak(&render(&text(8, 16), ShadingMode::Gouraud));
    assert!(
        (at_gouraud - want).length() > 3.0 || max_gouraud < 0.8 * max_phong,
        "Gouraud peak {max_gouraud} at {at_gouraud}, Phong {max_phong} at {want}"
    );
}

#[test]
fn the_same_image_with_one_and_two_threads() {
    let mut s = crate::scene::default_scene().unwrap();
    s.camera = s.camera.with_resolution(150, 90).unwrap();
    s.settings.renderer = crate::scene::RendererKind::Raster;
    for (spp, shading) in [1, 2].into_iter().flat_map(|spp| {
        [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong].map(|m| (spp, m))
    }) {
        s.settings.spp = spp;
        s.settings.raster.shading = shading;
        let with = |threads| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| render_film(&s))
        };
        assert_eq!(with(1), with(2), "{shading:?}, {spp} spp");
    }
}

#[test]
fn phong_shading_of_a_floor_is_the_local_model_where_each_pixel_ray_hits_it() {
    // Two quads on the plane y = 0, a Phong one (x < 0) and a Cook–Torrance
    // one (x > 0, no form over lanes): at every pixel the rasterizer shows
    // the local model at the point where the pixel's central ray meets the
    // plane, with N = +y, whether the pixels around see one material or
    // both.
    let text = "[camera]\neye = [0.3, 2, 3]\nlook_at = [0, 0, 0]\nresolution = [64, 48]\n\
        [[material]]\nname = \"phong\"\nmodel = \"phong\"\ndiffuse = [0.6, 0.3, 0.2]\nspecular = 0.5\nexponent = 20\n\
        [[material]]\nname = \"metal\"\nmodel = \"cook-torrance\"\ndiffuse = 0.2\nroughness = 0.3\n\
        [[light]]\ntype = \"point\"\nposition = [-1, 2, 1]\nintensity = 3\n\
        [[light]]\ntype = \"directional\"\ndirection = [0.3, -1, -0.2]\nirradiance = 1\n\
        [[shape]]\ntype = \"quad\"\ncorner = [-3, 0, 3]\nu = [3, 0, 0]\nv = [0, 0, -6]\nmaterial = \"phong\"\n\
        [[shape]]\ntype = \"quad\"\ncorner = [0, 0, 3]\nu = [3, 0, 0]\nv = [0, 0, -6]\nmaterial = \"metal\"\n";
    let s = scene(text);
    let image = render(text, ShadingMode::Phong);
    let r = Rasterizer::new(&s, s.settings.raster, 4, 8);
    let (mut checked, mut worst) = (0, 0.0f32);
    for (i, shown) in image.iter().enumerate() {
        let (x, y) = ((i % 64) as f32 + 0.5, (i / 64) as f32 + 0.5);
        let ray = s.camera.ray(Vec2::new(x, y));
        let p = ray.at(-ray.o.y / ray.d.y);
        // Pixels within a pixel of an edge may show either side.
        let margin = 0.1;
        if ray.d.y >= 0.0
            || p.x.abs() < margin
            || p.x.abs() > 3.0 - margin
            || p.z.abs() > 3.0 - margin
        {
            continue;
        }
        let want = r.shade(p, Vec3::Y, if p.x < 0.0 { 0 } else { 1 });
        let error = (*shown - want).map(f32::abs).max_component();
        worst = worst.max(error / want.max_component().max(0.1));
        checked += 1;
    }
    assert!(checked > 1000, "{checked} pixels");
    assert!(worst < 1e-3, "worst relative difference {worst}");
}

fn render_film(s: &Scene) -> Vec<u32> {
    let film = super::render(s);
    film.pixels()
        .iter()
        .flat_map(|p| p.to_array().map(f32::to_bits))
        .collect()
}

#[test]
fn shadow_maps_put_the_shadows_where_the_ray_tracer_does() {
    // A sphere above a floor under each kind of delta light in turn: the
    // rasterizer's shadowed floor pixels are the direct renderer's (up to a
    // thin rim at the shadows' edges), and inside the shadow only the
    // ambient term remains, exactly.
    for light in [
        "type = \"directional\"\ndirection = [0.4, -1, -0.3]\nirradiance = 2",
        "type = \"point\"\nposition = [-1, 3, 1]\nintensity = 20",
        "type = \"spot\"\nposition = [1, 3, 1]\nlook_at = [0, 0, 0]\nintensity = 20\ninner_angle = 35\nouter_angle = 40",
    ] {
        let text = format!(
            "[camera]\neye = [0, 3, 3]\nlook_at = [0, 0, 0]\nresolution = [64, 64]\n\
             [render]\nspp = 1\nshadows = true\ntessellation = [32, 64]\n\
             [[material]]\nname = \"m\"\nmodel = \"lambert\"\nreflectance = 0.5\n\
             [[light]]\n{light}\n[[light]]\ntype = \"ambient\"\nintensity = 0.1\n\
             [[shape]]\ntype = \"quad\"\ncorner = [-4, 0, 4]\nu = [8, 0, 0]\nv = [0, 0, -8]\nmaterial = \"m\"\n\
             [[shape]]\ntype = \"sphere\"\ncenter = [0, 0.8, 0]\nradius = 0.5\nmaterial = \"m\"\n"
        );
        let mut s = scene(&text);
        s.settings.renderer = crate::scene::RendererKind::Raster;
        let raster = super::render(&s);
        s.settings.renderer = crate::scene::RendererKind::Direct;
        let (direct, _) = crate::render::render(&s, &|_, _| {}).unwrap();
        let ambient = 0.5 * 0.1;
        let shadowed = |l: f32| (l - ambient).abs() < 1e-6;
        let (mut both, mut differ) = (0, 0);
        for (a, b) in raster.pixels().iter().zip(direct.pixels()) {
            match (shadowed(a.r), shadowed(b.r)) {
                (true, true) => both += 1,
                (false, false) => {}
                _ => differ += 1,
            }
        }
        assert!(both > 20, "{light}: a shadow of {both} pixels");
        assert!(
            differ * 5 < both,
            "{light}: {differ} pixels differ, {both} agree"
        );
    }
}

#[test]
fn eight_lanes_shade_as_the_local_model_does_point_by_point() {
    // Every model with a cosine form, one- and two-sided, lit from the
    // front and from behind by point (with and without attenuation), spot
    // and directional lights: the eight-lane path against the scalar local
    // model that the direct renderer's closed-form tests validate.
    let text = "[camera]\neye = [0, 1, 3]\nlook_at = [0, 0, 0]\nresolution = [8, 8]\n\
        [[material]]\nname = \"lambert\"\nmodel = \"lambert\"\nreflectance = [0.7, 0.3, 0.2]\n\
        [[material]]\nname = \"phong\"\nmodel = \"phong\"\ndiffuse = 0.4\nspecular = 0.5\nexponent = 32\n\
        [[material]]\nname = \"normalized\"\nmodel = \"phong\"\nform = \"normalized\"\ndiffuse = 0.3\nspecular = 0.6\nexponent = 7.5\n\
        [[material]]\nname = \"blinn\"\nmodel = \"blinn-phong\"\ndiffuse = 0.2\nspecular = 0.7\nexponent = 100\n\
        [[material]]\nname = \"one-sided\"\nmodel = \"blinn-phong\"\nform = \"normalized\"\ntwo_sided = false\nemission = [0.1, 0.2, 0.3]\n\
        [[light]]\ntype = \"point\"\nposition = [-2, 2.5, 2]\nintensity = [0.5, 0.5, 0.6]\n\
        [[light]]\ntype = \"point\"\nposition = [1, 3, -1]\nintensity = 2\nattenuation = [1, 0.2, 0.05]\n\
        [[light]]\ntype = \"spot\"\nposition = [0, 3, 0]\nlook_at = [0, 0, 0]\nintensity = 4\nexponent = 3\ninner_angle = 15\nouter_angle = 40\n\
        [[light]]\ntype = \"directional\"\ndirection = [-0.86, -0.43, -0.26]\nirradiance = 0.7\n\
        [[light]]\ntype = \"ambient\"\nintensity = [0.1, 0.1, 0.2]\n\
        [[shape]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\nmaterial = \"lambert\"\n";
    let s = scene(text);
    let settings = s.settings.raster;
    let r = Rasterizer::new(&s, settings, 8, 16);
    let packets = r.packets.as_ref().expect("delta lights only");
    let mut rng = crate::test_support::Rng::new(11);
    let mut worst: f32 = 0.0;
    for material in 0..s.materials.len() as u32 {
        assert!(packets.supports(material));
        for _ in 0..200 {
            let points: Vec<ShadePoint> = (0..crate::lanes::WIDTH)
                .map(|_| ShadePoint {
                    p: rng.vec3(-1.5, 1.5),
                    n: rng.unit_vector(),
                    material,
                })
                .collect();
            let mut lanes = [Rgb::BLACK; crate::lanes::WIDTH];
            packets.shade(&points, &mut lanes);
            for (q, l) in points.iter().zip(lanes) {
                let want = r.shade(q.p, q.n, q.material);
                let error = (l - want).map(f32::abs).max_component();
                worst = worst.max(error / want.max_component().max(1.0));
            }
        }
    }
    assert!(worst < 1e-4, "worst relative difference {worst}");
}

#[test]
fn a_rasterizer_switched_to_another_mode_draws_what_a_new_one_does() {
    // The points flat and Gouraud shading light are kept between frames,
    // for the mode they were made for.
    let mut s = crate::scene::default_scene().unwrap();
    s.camera = s.camera.with_resolution(48, 32).unwrap();
    let draw = |r: &mut Rasterizer| {
        let mut image = vec![Rgb::BLACK; 48 * 32];
        r.frame(&mut image, |l| l);
        image
    };
    let fresh = |shading| {
        let settings = RasterSettings {
            shading,
            ..s.settings.raster
        };
        draw(&mut Rasterizer::new(&s, settings, 8, 16))
    };
    let mut r = Rasterizer::new(&s, s.settings.raster, 8, 16);
    for shading in [
        ShadingMode::Flat,
        ShadingMode::Gouraud,
        ShadingMode::Phong,
        ShadingMode::Flat,
    ] {
        r.settings.shading = shading;
        assert_eq!(draw(&mut r), fresh(shading), "{shading:?}");
    }
}

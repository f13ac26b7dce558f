//! `[[material]]` tables: a lighting model and its parameters, checked.
//!
//! | `model` | parameters |
//! |---|---|
//! | `lambert` | `reflectance` |
//! | `mirror` | Fresnel keys (default `f0 = 1`) |
//! | `phong`, `blinn-phong` | `ambient`, `diffuse`, `specular`, `exponent`, `form` |
//! | `cook-torrance` | `diffuse`, `distribution`, `shadowing`, `roughness`, `normalization`, Fresnel keys (default `ior = 1.5`) |
//!
//! Fresnel keys (at most one of): `conductor = "Cu"`, `eta = [r, g, b]` with
//! `k = [r, g, b]`, `ior = n`, `f0 = [r, g, b]`. Every material may emit
//! (`emission`).

use super::Material;
use super::reader::{Field, Table};
use crate::brdf::cook_torrance::{Normalization, Shadowing};
use crate::brdf::phong::{Form, Highlight};
use crate::brdf::{CookTorrance, Distribution, Fresnel, Lambert, Microfacet, Mirror, Model, Phong};
use crate::error::Result;
use crate::spectrum::{Spectrum, ior};

/// The model names `model = …` accepts.
pub const MODELS: &[&str] = &["lambert", "mirror", "phong", "blinn-phong", "cook-torrance"];

const COMMON: &[&str] = &["name", "model", "emission", "two_sided"];
const FRESNEL: &[&str] = &["conductor", "eta", "k", "ior", "f0"];

/// The keys a model accepts: the common ones plus its own.
fn keys(own: &[&'static str], fresnel: bool) -> Vec<&'static str> {
    let mut k: Vec<&str> = COMMON.iter().chain(own).copied().collect();
    if fresnel {
        k.extend(FRESNEL);
    }
    k
}

pub(super) fn material(t: &Table, name: String) -> Result<Material> {
    let kind = t.require("model")?;
    let model = match kind.str()? {
        "lambert" => {
            t.only(&keys(&["reflectance"], false))?;
            Model::Lambert(Lambert {
                reflectance: color_or(t, "reflectance", 0.8)?,
            })
        }
        "mirror" => {
            t.only(&keys(&[], true))?;
            Model::Mirror(Mirror {
                fresnel: fresnel(
                    t,
                    Fresnel::Schlick {
                        f0: Spectrum::WHITE,
                    },
                )?,
            })
        }
        m @ ("phong" | "blinn-phong") => {
            t.only(&keys(
                &["ambient", "diffuse", "specular", "exponent", "form"],
                false,
            ))?;
            Model::Phong(phong(
                t,
                if m == "phong" {
                    Highlight::MirrorDirection
                } else {
                    Highlight::HalfVector
                },
            )?)
        }
        "cook-torrance" => {
            t.only(&keys(
                &[
                    "diffuse",
                    "distribution",
                    "shadowing",
                    "roughness",
                    "normalization",
                ],
                true,
            ))?;
            Model::CookTorrance(cook_torrance(t)?)
        }
        other => {
            return Err(kind.error(format!(
                "unknown model `{other}`; expected one of: {}",
                MODELS.join(", ")
            )));
        }
    };
    let emission = match t.get("emission") {
        Some(f) => f.color(None)?,
        None => Spectrum::BLACK,
    };
    let two_sided = match t.get("two_sided") {
        Some(f) => f.bool()?,
        None => true,
    };
    Ok(Material {
        name,
        model,
        emission,
        two_sided,
    })
}

/// A reflectance in [0, 1] per channel, or its default.
fn color_or(t: &Table, key: &str, default: f32) -> Result<Spectrum> {
    t.get(key)
        .map_or(Ok(Spectrum::gray(default)), |f| f.color(Some(1.0)))
}

/// One of a fixed set of names.
fn choice<T: Copy>(t: &Table, key: &str, options: &[(&str, T)], default: T) -> Result<T> {
    let Some(f) = t.get(key) else {
        return Ok(default);
    };
    let s = f.str()?;
    options
        .iter()
        .find(|(n, _)| *n == s)
        .map(|(_, v)| *v)
        .ok_or_else(|| {
            let names: Vec<&str> = options.iter().map(|(n, _)| *n).collect();
            f.error(format!(
                "unknown value `{s}`; expected one of: {}",
                names.join(", ")
            ))
        })
}

fn phong(t: &Table, highlight: Highlight) -> Result<Phong> {
    let diffuse = color_or(t, "diffuse", 0.5)?;
    let specular = color_or(t, "specular", 0.5)?;
    let ambient = t
        .get("ambient")
        .map_or(Ok(diffuse), |f| f.color(Some(1.0)))?;
    let exponent = match t.get("exponent") {
        Some(f) => f.number_where(
            |m| (0.0..=1e6).contains(&m),
            "the exponent must be in [0, 1e6]",
        )?,
        None => 32.0,
    };
    let form = choice(
        t,
        "form",
        &[("course", Form::Course), ("normalized", Form::Normalized)],
        Form::Course,
    )?;
    if form == Form::Normalized && (diffuse + specular).max_component() > 1.0 {
        let f = t.get("specular").or_else(|| t.get("diffuse"));
        let msg = "the normalized form conserves energy only with diffuse + specular ≤ 1 in every channel";
        return Err(match f {
            Some(f) => f.error(msg),
            None => t.src.error(t.span.clone(), &t.path, msg),
        });
    }
    Ok(Phong {
        ambient,
        diffuse,
        specular,
        exponent,
        form,
        highlight,
    })
}

fn cook_torrance(t: &Table) -> Result<CookTorrance> {
    let diffuse = color_or(t, "diffuse", 0.0)?;
    let distribution = choice(
        t,
        "distribution",
        &[
            ("beckmann", Distribution::Beckmann),
            ("ggx", Distribution::Ggx),
        ],
        Distribution::Beckmann,
    )?;
    let shadowing = choice(
        t,
        "shadowing",
        &[
            ("v-groove", Shadowing::VGroove),
            ("smith", Shadowing::Smith),
        ],
        Shadowing::VGroove,
    )?;
    let normalization = choice(
        t,
        "normalization",
        &[
            ("physical", Normalization::Physical),
            ("course", Normalization::Course),
        ],
        Normalization::Physical,
    )?;
    let roughness = match t.get("roughness") {
        Some(f) => f.number_where(
            |m| m > 0.0 && m <= 10.0,
            "the roughness m (RMS facet slope) must be in (0, 10]",
        )?,
        None => 0.3,
    };
    Ok(CookTorrance {
        diffuse,
        microfacet: Microfacet {
            distribution,
            roughness,
        },
        shadowing,
        fresnel: fresnel(t, Fresnel::Dielectric { eta: 1.5 })?,
        normalization,
    })
}

/// The Fresnel term from at most one of `conductor`, `eta` + `k`, `ior`, `f0`.
fn fresnel(t: &Table, default: Fresnel) -> Result<Fresnel> {
    let given: Vec<Field> = ["conductor", "eta", "ior", "f0"]
        .iter()
        .filter_map(|k| t.get(k))
        .collect();
    if given.len() > 1 {
        return Err(given[1].error(format!(
            "give only one Fresnel term: conductor, eta (with k), ior or f0 (`{}` is given too)",
            given[0].path
        )));
    }
    let k = t.get("k");
    let Some(f) = given.first() else {
        return match k {
            Some(k) => Err(k.error("k (the extinction coefficient) needs eta")),
            None => Ok(default),
        };
    };
    let key = f.path.rsplit('.').next().unwrap_or_default();
    if let Some(k) = k.as_ref().filter(|_| key != "eta") {
        return Err(k.error("k belongs with eta, not with conductor, ior or f0"));
    }
    match key {
        "conductor" => {
            let name = f.str()?;
            let c = ior::conductor(name).ok_or_else(|| {
                f.error(format!(
                    "unknown conductor `{name}`; expected one of: {}",
                    ior::CONDUCTORS.join(", ")
                ))
            })?;
            Ok(Fresnel::Measured(c))
        }
        "eta" => {
            let k = k.ok_or_else(|| {
                f.error(
                    "eta needs k, the extinction coefficient (k = 0 for a dielectric; or use ior)",
                )
            })?;
            let eta = f.color(None)?;
            if eta.r.min(eta.g).min(eta.b) <= 0.0 {
                return Err(f.error("the real part of the index must be positive"));
            }
            Ok(Fresnel::Conductor {
                eta,
                k: k.color(None)?,
            })
        }
        "ior" => Ok(Fresnel::Dielectric {
            eta: f.number_where(
                |n| n > 0.0 && n <= 10.0,
                "the index of refraction must be in (0, 10]",
            )?,
        }),
        _ => Ok(Fresnel::Schlick {
            f0: f.color(Some(1.0))?,
        }),
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use crate::brdf::{Fresnel, Model};
    use crate::error::Error;
    use crate::scene::{Scene, parse_str};

    const CAMERA: &str =
        "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n\n[[material]]\nname = \"m\"\n";

    fn load(material_lines: &str) -> Result<Scene, Error> {
        parse_str(
            &format!("{CAMERA}{material_lines}\n"),
            Path::new("m.toml"),
            &|_| Err("no meshes".into()),
        )
    }

    fn field_of_error(material_lines: &str) -> (usize, String, String) {
        match load(material_lines) {
            Err(Error::Scene {
                line,
                field,
                message,
                ..
            }) => (line, field, message),
            other => panic!("{material_lines:?} gave {other:?}"),
        }
    }

    #[test]
    fn named_conductors_use_the_measured_indices() {
        let s = load("model = \"cook-torrance\"\nconductor = \"Cu\"\nroughness = 0.1").unwrap();
        let Model::CookTorrance(ct) = &s.materials[0].model else {
            panic!()
        };
        let Fresnel::Measured(c) = &ct.fresnel else {
            panic!()
        };
        let (eta, k) = (&c.eta, &c.k);
        // Mitsuba 3's RGB reduction of the same copper tables.
        assert!(
            (eta.r - 0.2010).abs() < 1e-3
                && (eta.g - 0.9237).abs() < 1e-3
                && (eta.b - 1.1022).abs() < 1e-3
        );
        assert!(
            (k.r - 3.9133).abs() < 1e-3
                && (k.g - 2.4530).abs() < 1e-3
                && (k.b - 2.1421).abs() < 1e-3
        );
        assert_eq!(ct.microfacet.roughness, 0.1);
    }

    #[test]
    fn every_model_reads_with_defaults() {
        for m in super::MODELS {
            let s = load(&format!("model = \"{m}\"")).unwrap_or_else(|e| panic!("{m}: {e}"));
            assert_eq!(s.materials.len(), 1);
        }
    }

    #[test]
    fn bad_parameters_name_their_field() {
        let cases = [
            (
                "model = \"cook-torrance\"\nroughness = -0.1",
                "material[0].roughness",
                "roughness",
            ),
            (
                "model = \"cook-torrance\"\nroughness = 0",
                "material[0].roughness",
                "roughness",
            ),
            (
                "model = \"cook-torrance\"\nior = 1.5\nf0 = 0.04",
                "material[0].f0",
                "only one Fresnel term",
            ),
            (
                "model = \"cook-torrance\"\neta = [0.2, 0.9, 1.1]",
                "material[0].eta",
                "needs k",
            ),
            (
                "model = \"cook-torrance\"\nk = [3, 2, 2]",
                "material[0].k",
                "needs eta",
            ),
            (
                "model = \"cook-torrance\"\nconductor = \"Xx\"",
                "material[0].conductor",
                "Ag, Al, Au, Cr, Cu",
            ),
            (
                "model = \"cook-torrance\"\ndistribution = \"phong\"",
                "material[0].distribution",
                "beckmann, ggx",
            ),
            (
                "model = \"phong\"\nexponent = -2",
                "material[0].exponent",
                "exponent",
            ),
            (
                "model = \"phong\"\nform = \"normalized\"\ndiffuse = 0.7\nspecular = 0.5",
                "material[0].specular",
                "energy",
            ),
            (
                "model = \"phong\"\nspecular = 1.2",
                "material[0].specular",
                "[0, 1]",
            ),
            (
                "model = \"lambert\"\nroughness = 0.2",
                "material[0].roughness",
                "unknown field",
            ),
            (
                "model = \"ward\"",
                "material[0].model",
                "lambert, mirror, phong, blinn-phong, cook-torrance",
            ),
        ];
        for (lines, want_field, want_msg) in cases {
            let (line, field, msg) = field_of_error(lines);
            assert_eq!(field, want_field, "{lines:?}: {msg}");
            assert!(msg.contains(want_msg), "{lines:?}: {msg}");
            assert!(line >= 7, "{lines:?}: line {line}");
        }
    }
}

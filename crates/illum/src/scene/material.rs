//! `[[material]]` tables: a lighting model and its parameters, read by
//! the model's spec ([`crate::brdf::MODELS`]) after the keys every
//! material has ([`MATERIAL`]).

use super::Material;
use super::reader::Table;
use super::values::{locate, read};
use crate::brdf::{MODEL_NAMES, model_spec};
use crate::error::Result;
use crate::params::{Default, Interval, Kind, Param, Spec};

/// The keys of every `[[material]]`, whatever its model.
pub const MATERIAL: Spec = Spec {
    name: "material",
    meaning: "a named material: a lighting model and the radiance it emits",
    params: &[
        Param {
            name: "name",
            kind: Kind::Text,
            default: Default::Required,
            unit: "",
            meaning: "the name shapes use in `material = \"...\"`; names are unique",
        },
        Param {
            name: "model",
            kind: Kind::Choice(MODEL_NAMES),
            default: Default::Required,
            unit: "",
            meaning: "the lighting model; its own keys follow",
        },
        Param {
            name: "two_sided",
            kind: Kind::Bool,
            default: Default::Bool(true),
            unit: "",
            meaning: "whether the surface reflects on both sides (false: black from behind, as Mitsuba 3's BSDFs)",
        },
        Param {
            name: "emission",
            kind: Kind::Colour(Interval::at_least(0.0)),
            default: Default::Grey(0.0),
            unit: "W/(m² sr)",
            meaning: "L_e, the radiance emitted from the front side (an emitting shape is an area light)",
        },
    ],
};

pub(super) fn material(t: &Table, name: String) -> Result<Material> {
    let common = read(t, &MATERIAL)?;
    let kind = common.choice_name("model").unwrap_or_default();
    let model = model_spec(kind).expect("a model of MODEL_NAMES");
    let keys: Vec<&str> = MATERIAL
        .params
        .iter()
        .chain(model.spec.params)
        .map(|p| p.name)
        .collect();
    t.only(&keys)?;
    let values = read(t, model.spec)?;
    let model = (model.build)(&values).map_err(|e| locate(t, e))?;
    let located = |e| locate(t, e);
    Ok(Material {
        name,
        model,
        emission: common.colour("emission").map_err(located)?,
        two_sided: common.bool("two_sided").map_err(located)?,
    })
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
        for m in crate::brdf::MODEL_NAMES {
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
            // Below the range the model is finite on (it gave NaN), and a
            // number that is 0 as an f32.
            (
                "model = \"cook-torrance\"\nroughness = 1e-30",
                "material[0].roughness",
                "roughness",
            ),
            (
                "model = \"cook-torrance\"\nior = 1e-320",
                "material[0].ior",
                "range of f32",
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

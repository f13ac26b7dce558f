//! docs/scene-format.md's tables of the materials' and lights' keys are
//! the parameter specs themselves ([`illum::params::Spec::markdown`]): this
//! test fails, printing the table to paste, where the doc and a spec differ.

use illum::params::Spec;

#[test]
fn the_scene_format_tables_are_the_specs() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/scene-format.md");
    let doc = std::fs::read_to_string(path).expect("docs/scene-format.md");
    let specs: Vec<&Spec> = std::iter::once(&illum::scene::MATERIAL)
        .chain(illum::brdf::MODELS.iter().map(|m| m.spec))
        .chain(illum::light::LIGHTS.iter().map(|l| l.spec))
        .collect();
    let mut missing = Vec::new();
    for spec in specs {
        let table = spec.markdown();
        if !doc.contains(&table) {
            missing.push(format!("<!-- spec: {} -->\n{table}", spec.name));
        }
    }
    assert!(
        missing.is_empty(),
        "docs/scene-format.md lacks these tables:\n\n{}",
        missing.join("\n")
    );
}

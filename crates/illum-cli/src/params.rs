//! A parameter spec ([`illum::params::Spec`]) for people (an aligned
//! table) and for programs (JSON).

use illum::params::{Default, Interval, Kind, Spec};
use serde_json::{Value, json};

/// The spec as an aligned text table under a line naming it.
pub fn table(spec: &Spec) -> String {
    let header = ["key", "type", "unit", "default", "range", "meaning"];
    let rows: Vec<[String; 6]> = spec
        .params
        .iter()
        .map(|p| {
            let unit = if p.unit.is_empty() { "–" } else { p.unit };
            [
                p.name.to_string(),
                p.kind.type_name().to_string(),
                unit.to_string(),
                p.default.to_string(),
                p.kind.range(),
                p.meaning.to_string(),
            ]
        })
        .collect();
    let mut width = header.map(|h| h.chars().count());
    for row in &rows {
        for (w, cell) in width.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let line = |cells: [&str; 6]| {
        let mut s = String::new();
        for (i, (cell, w)) in cells.iter().zip(width).enumerate() {
            if i + 1 == cells.len() {
                s += cell;
            } else {
                s += &format!("{cell}{}  ", " ".repeat(w - cell.chars().count()));
            }
        }
        s.trim_end().to_string() + "\n"
    };
    let mut s = format!("{}: {}\n", spec.name, spec.meaning);
    s += &line(header);
    for row in &rows {
        s += &line(row.each_ref().map(String::as_str));
    }
    s
}

/// The spec as JSON: its name, meaning and parameters, each with its type,
/// unit, default, range (numbers: min, max and whether each end is open;
/// choices: their names) and meaning.
pub fn json(spec: &Spec) -> Value {
    let params: Vec<Value> = spec
        .params
        .iter()
        .map(|p| {
            let mut v = json!({
                "name": p.name,
                "type": p.kind.type_name(),
                "unit": p.unit,
                "default": default(&p.default),
                "required": p.default == Default::Required,
                "range": p.kind.range(),
                "meaning": p.meaning,
            });
            let o = v.as_object_mut().expect("an object");
            match p.kind {
                Kind::Number(i) | Kind::Colour(i) | Kind::Triple(i) => {
                    o.insert("interval".into(), interval(&i));
                }
                Kind::Choice(names) => {
                    o.insert("choices".into(), json!(names));
                }
                Kind::Vector | Kind::Bool | Kind::Text | Kind::File => {}
            }
            match p.default {
                Default::SameAs(other) => {
                    o.insert("same_as".into(), json!(other));
                }
                Default::Otherwise(text) => {
                    o.insert("when_absent".into(), json!(text));
                }
                _ => {}
            }
            v
        })
        .collect();
    json!({ "name": spec.name, "meaning": spec.meaning, "params": params })
}

/// The default as a value (null where there is none).
fn default(d: &Default) -> Value {
    match *d {
        Default::Number(x) | Default::Grey(x) => json!(x),
        Default::Choice(c) => json!(c),
        Default::Bool(b) => json!(b),
        Default::Required | Default::Absent | Default::SameAs(_) | Default::Otherwise(_) => {
            Value::Null
        }
    }
}

fn interval(i: &Interval) -> Value {
    json!({ "min": i.lo, "max": i.hi, "min_open": i.lo_open, "max_open": i.hi_open })
}

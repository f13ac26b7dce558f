//! Reading a table by a parameter spec ([`crate::params`]): each key the
//! spec declares, checked against its type and range, or its default.

use super::reader::{Field, Table};
use crate::error::{Error, Result};
use crate::params::{Default, Kind, ParamError, Spec, Value, Values};
use crate::spectrum::Rgb;

/// The values `t` gives for `spec`'s parameters, each checked, with the
/// defaults of those it does not give. (Keys outside the spec are the
/// caller's to refuse, with [`Table::only`].)
pub(super) fn read(t: &Table, spec: &Spec) -> Result<Values> {
    let mut v = Values::default();
    for p in spec.params {
        let value = match t.get(p.name) {
            Some(f) => Some(value(&f, p.name, &p.kind)?),
            None => match p.default {
                Default::Required => {
                    t.require(p.name)?;
                    None
                }
                Default::Number(x) => Some(Value::Number(x)),
                Default::Grey(g) => Some(Value::Colour(Rgb::gray(g as f32))),
                Default::Choice(c) => Some(Value::Choice(c)),
                Default::Bool(b) => Some(Value::Bool(b)),
                Default::Absent | Default::Otherwise(_) | Default::SameAs(_) => None,
            },
        };
        if let Some(value) = value {
            v.set(p.name, value);
        }
    }
    for p in spec.params {
        if let (Default::SameAs(other), None) = (p.default, t.get(p.name))
            && let Some(value) = v.get(other).cloned()
        {
            v.set(p.name, value);
        }
    }
    Ok(v)
}

/// The value of field `f`, parameter `name` of type `kind`.
fn value(f: &Field, name: &str, kind: &Kind) -> Result<Value> {
    let out_of_range = |x: f64, rule: String| {
        // 1e-30 rather than 0.000…001.
        let x = if x != 0.0 && !(1e-4..1e6).contains(&x.abs()) {
            format!("{x:e}")
        } else {
            format!("{x}")
        };
        f.error(format!("{x} is out of range: {rule}"))
    };
    Ok(match kind {
        Kind::Number(i) => {
            let x = f.number()?;
            // Checked as the f32 the model gets too (1e-320 is 0 there).
            if !i.contains(x) || !i.contains(x as f32 as f64) {
                return Err(out_of_range(x, format!("{name} must be {}", i.phrase())));
            }
            Value::Number(x)
        }
        Kind::Colour(i) => {
            let c = f.color(None)?;
            if let Some(&x) = c.to_array().iter().find(|&&x| !i.contains(x as f64)) {
                let rule = format!("each channel must be {}", i.phrase());
                return Err(out_of_range(x as f64, rule));
            }
            Value::Colour(c)
        }
        Kind::Vector => Value::Vector(f.vec3()?.as_dvec3().to_array()),
        Kind::Triple(i) => {
            let xs = f.numbers::<3>()?;
            if let Some(&x) = xs.iter().find(|&&x| !i.contains(x as f64)) {
                let rule = format!("each must be {}", i.phrase());
                return Err(out_of_range(x as f64, rule));
            }
            Value::Vector(xs.map(f64::from))
        }
        Kind::Choice(names) => {
            let s = f.str()?;
            let found = names.iter().find(|n| **n == s).ok_or_else(|| {
                f.error(format!(
                    "unknown {name} `{s}`; expected one of: {}",
                    names.join(", ")
                ))
            })?;
            Value::Choice(found)
        }
        Kind::Bool => Value::Bool(f.bool()?),
        Kind::Text => Value::Text(f.str()?.to_owned()),
        Kind::File => {
            let s = f.str()?;
            if s.is_empty() {
                return Err(f.error("must not be empty"));
            }
            Value::File(s.to_owned())
        }
    })
}

/// `e` as an error at the first of its parameters that `t` gives, else at
/// the table (under the first parameter's name).
pub(super) fn locate(t: &Table, e: ParamError) -> Error {
    match e.params.iter().find_map(|p| t.get(p)) {
        Some(f) => f.error(e.message),
        None => {
            let path = match e.params.first() {
                Some(p) => format!("{}.{p}", t.path),
                None => t.path.clone(),
            };
            t.src.error(t.span.clone(), &path, e.message)
        }
    }
}

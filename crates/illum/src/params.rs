//! Parameter specs: what a lighting model or a light takes, declared once
//! beside the model. Each parameter has a name, a type, a range, a default,
//! a unit and a one-line meaning; the scene reader checks a table against
//! the spec and hands the model its [`Values`], `illum brdf params` prints
//! the spec, and `docs/scene-format.md`'s tables are [`Spec::markdown`].

use std::fmt;
use std::str::FromStr;

use crate::spectrum::Rgb;

/// The parameters of one model or light.
#[derive(Debug)]
pub struct Spec {
    /// Its name in a scene file (`model = "…"`, `type = "…"`).
    pub name: &'static str,
    /// One line: what it is.
    pub meaning: &'static str,
    pub params: &'static [Param],
}

/// One parameter.
#[derive(Clone, Copy, Debug)]
pub struct Param {
    /// The key in a scene file.
    pub name: &'static str,
    pub kind: Kind,
    pub default: Default,
    /// The unit, or "" for a pure number.
    pub unit: &'static str,
    /// One line: what it means (the lecture's symbol first).
    pub meaning: &'static str,
}

/// A parameter's type and range.
#[derive(Clone, Copy, Debug)]
pub enum Kind {
    /// A finite number in the interval.
    Number(Interval),
    /// `[r, g, b]` or one number for all three, each channel in the interval.
    Colour(Interval),
    /// `[x, y, z]`: three finite numbers.
    Vector,
    /// Three finite numbers, each in the interval.
    Triple(Interval),
    /// One of the names.
    Choice(&'static [&'static str]),
    Bool,
    /// Any string.
    Text,
    /// A path relative to the scene file.
    File,
}

/// An interval of the real line; `None` ends are unbounded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    pub lo: Option<f64>,
    pub hi: Option<f64>,
    pub lo_open: bool,
    pub hi_open: bool,
}

impl Interval {
    /// [lo, hi].
    pub const fn closed(lo: f64, hi: f64) -> Self {
        Self {
            lo: Some(lo),
            hi: Some(hi),
            lo_open: false,
            hi_open: false,
        }
    }

    /// (lo, hi].
    pub const fn open_closed(lo: f64, hi: f64) -> Self {
        Self {
            lo_open: true,
            ..Self::closed(lo, hi)
        }
    }

    /// (lo, hi).
    pub const fn open(lo: f64, hi: f64) -> Self {
        Self {
            hi_open: true,
            ..Self::open_closed(lo, hi)
        }
    }

    /// [lo, ∞).
    pub const fn at_least(lo: f64) -> Self {
        Self {
            lo: Some(lo),
            hi: None,
            lo_open: false,
            hi_open: true,
        }
    }

    /// (lo, ∞).
    pub const fn above(lo: f64) -> Self {
        Self {
            lo_open: true,
            ..Self::at_least(lo)
        }
    }

    /// (−∞, ∞).
    pub const ANY: Self = Self {
        lo: None,
        hi: None,
        lo_open: true,
        hi_open: true,
    };

    /// "in [0, 1]" for a bounded interval, else "≥ 0", "> 0", ….
    pub fn phrase(&self) -> String {
        match (self.lo, self.hi) {
            (Some(_), Some(_)) => format!("in {self}"),
            _ => self.to_string(),
        }
    }

    pub fn contains(&self, x: f64) -> bool {
        let above = match self.lo {
            Some(lo) if self.lo_open => x > lo,
            Some(lo) => x >= lo,
            None => true,
        };
        let below = match self.hi {
            Some(hi) if self.hi_open => x < hi,
            Some(hi) => x <= hi,
            None => true,
        };
        above && below && x.is_finite()
    }
}

/// `[0, 1]`, `(0, 10]`, `≥ 0`, `> 0` or `any`.
impl fmt::Display for Interval {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match (self.lo, self.hi) {
            (Some(lo), Some(hi)) => {
                let (a, b) = (
                    if self.lo_open { '(' } else { '[' },
                    if self.hi_open { ')' } else { ']' },
                );
                write!(f, "{a}{}, {}{b}", number(lo), number(hi))
            }
            (Some(lo), None) => {
                write!(f, "{} {}", if self.lo_open { ">" } else { "≥" }, number(lo))
            }
            (None, Some(hi)) => {
                write!(f, "{} {}", if self.hi_open { "<" } else { "≤" }, number(hi))
            }
            (None, None) => write!(f, "any"),
        }
    }
}

/// A number as a scene file would write it: `1e6` rather than `1000000`.
fn number(x: f64) -> String {
    if x != 0.0 && x.abs() >= 1e4 && x.log10().fract() == 0.0 {
        format!("1e{}", x.log10() as i32)
    } else {
        format!("{x}")
    }
}

impl Kind {
    /// The type's name: number, colour, vec3, [number ×3], choice, boolean, file.
    pub fn type_name(&self) -> &'static str {
        match self {
            Kind::Number(_) => "number",
            Kind::Colour(_) => "colour",
            Kind::Vector => "vec3",
            Kind::Triple(_) => "[number, number, number]",
            Kind::Choice(_) => "string",
            Kind::Bool => "boolean",
            Kind::Text => "string",
            Kind::File => "path",
        }
    }

    /// The values it accepts: an interval, or the names of a choice.
    pub fn range(&self) -> String {
        match self {
            Kind::Number(i) | Kind::Colour(i) | Kind::Triple(i) => i.to_string(),
            Kind::Choice(names) => names.join(", "),
            Kind::Vector | Kind::Text => "any".into(),
            Kind::Bool => "true, false".into(),
            Kind::File => ".exr or .pfm image".into(),
        }
    }
}

/// What a parameter is when a table does not give it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Default {
    /// It must be given.
    Required,
    /// It is absent (an optional term).
    Absent,
    Number(f64),
    /// A grey: the same value in every channel.
    Grey(f64),
    Choice(&'static str),
    Bool(bool),
    /// The value of another parameter of the same table.
    SameAs(&'static str),
    /// Absent; the model then uses what the text says.
    Otherwise(&'static str),
}

impl fmt::Display for Default {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            Default::Required => write!(f, "required"),
            Default::Absent => write!(f, "none"),
            Default::Number(x) | Default::Grey(x) => write!(f, "{}", number(*x)),
            Default::Choice(c) => write!(f, "\"{c}\""),
            Default::Bool(b) => write!(f, "{b}"),
            Default::SameAs(p) => write!(f, "= {p}"),
            Default::Otherwise(text) => write!(f, "none: {text}"),
        }
    }
}

impl Spec {
    /// The parameter called `name`.
    pub fn param(&self, name: &str) -> Option<&'static Param> {
        self.params.iter().find(|p| p.name == name)
    }

    /// The spec as a Markdown table: key, type, unit, default, range and
    /// meaning (the tables of `docs/scene-format.md`).
    pub fn markdown(&self) -> String {
        let mut s = String::from(
            "| key | type | unit | default | range | meaning |\n|---|---|---|---|---|---|\n",
        );
        for p in self.params {
            let unit = if p.unit.is_empty() { "–" } else { p.unit };
            s += &format!(
                "| `{}` | {} | {unit} | {} | {} | {} |\n",
                p.name,
                p.kind.type_name(),
                p.default,
                p.kind.range(),
                p.meaning
            );
        }
        s
    }
}

/// A parameter's value as read from a table (or its default).
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Number(f64),
    Colour(Rgb),
    Vector([f64; 3]),
    Choice(&'static str),
    Bool(bool),
    Text(String),
    File(String),
}

/// The values of a spec's parameters that a table gives or defaults: what
/// a model or a light is made from.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Values {
    entries: Vec<(&'static str, Value)>,
}

/// A problem with values that are each in range but do not go together,
/// at the first of `params` that the table gives (else at the table).
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    pub params: Vec<&'static str>,
    pub message: String,
}

impl ParamError {
    pub fn new(params: &[&'static str], message: impl Into<String>) -> Self {
        Self {
            params: params.to_vec(),
            message: message.into(),
        }
    }
}

impl Values {
    pub fn set(&mut self, name: &'static str, value: Value) {
        self.entries.retain(|(n, _)| *n != name);
        self.entries.push((name, value));
    }

    pub fn get(&self, name: &str) -> Option<&Value> {
        self.entries
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| v)
    }

    /// Whether the table gives `name` (or it has a default).
    pub fn has(&self, name: &str) -> bool {
        self.get(name).is_some()
    }

    fn missing(name: &'static str) -> ParamError {
        ParamError::new(
            &[],
            format!("{name}: no value (the spec and the model disagree)"),
        )
    }

    pub fn number(&self, name: &'static str) -> Result<f32, ParamError> {
        match self.get(name) {
            Some(Value::Number(x)) => Ok(*x as f32),
            _ => Err(Self::missing(name)),
        }
    }

    pub fn colour(&self, name: &'static str) -> Result<Rgb, ParamError> {
        match self.get(name) {
            Some(Value::Colour(c)) => Ok(*c),
            _ => Err(Self::missing(name)),
        }
    }

    /// A vector or a triple, if given.
    pub fn vector(&self, name: &'static str) -> Option<[f64; 3]> {
        match self.get(name) {
            Some(Value::Vector(v)) => Some(*v),
            _ => None,
        }
    }

    pub fn bool(&self, name: &'static str) -> Result<bool, ParamError> {
        match self.get(name) {
            Some(Value::Bool(b)) => Ok(*b),
            _ => Err(Self::missing(name)),
        }
    }

    pub fn file(&self, name: &'static str) -> Option<&str> {
        match self.get(name) {
            Some(Value::File(f)) => Some(f),
            _ => None,
        }
    }

    /// A choice, as the enum whose names the spec lists.
    pub fn choice<T: FromStr>(&self, name: &'static str) -> Result<T, ParamError> {
        match self.get(name) {
            Some(Value::Choice(c)) => c.parse().map_err(|_| Self::missing(name)),
            _ => Err(Self::missing(name)),
        }
    }

    /// The name of a choice, if given.
    pub fn choice_name(&self, name: &'static str) -> Option<&'static str> {
        match self.get(name) {
            Some(Value::Choice(c)) => Some(c),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn intervals_hold_what_they_say_and_print_as_written() {
        let i = Interval::open_closed(0.0, 10.0);
        assert!(!i.contains(0.0) && i.contains(1e-9) && i.contains(10.0) && !i.contains(10.1));
        assert!(!i.contains(f64::NAN));
        assert_eq!(i.to_string(), "(0, 10]");
        assert_eq!(Interval::closed(0.0, 1e6).to_string(), "[0, 1e6]");
        assert_eq!(Interval::open(0.0, 90.0).to_string(), "(0, 90)");
        assert_eq!(Interval::at_least(0.0).to_string(), "≥ 0");
        assert!(
            Interval::at_least(0.0).contains(1e30) && !Interval::at_least(0.0).contains(-1e-30)
        );
        assert!(!Interval::above(0.0).contains(0.0));
        assert!(!Interval::ANY.contains(f64::INFINITY));
    }
}

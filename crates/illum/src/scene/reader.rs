//! Typed, checked access to a TOML document as toml's parser gives it
//! ([`DeTable`]: every key and value with its byte span, tables in file
//! order). Every accessor knows the key path and the span of what it reads,
//! so every error it returns names the file, line, column and field.
//! [`Table::only`] rejects keys a table does not accept, naming those it
//! does.

use std::ops::Range;
use std::path::Path;

use glam::Vec3;
use toml::Spanned;
use toml::de::{DeInteger, DeString, DeTable, DeValue};

use crate::error::{Error, Result};
use crate::spectrum::Rgb;

/// How far from the origin a coordinate may lie, in scene units (metres):
/// squared distances within a scene of this size stay finite in f32.
pub const EXTENT: f64 = 1e18;

/// Why [`EXTENT`] holds, for messages.
pub const EXTENT_RULE: &str =
    "coordinates must stay within it so that squared distances are finite in f32";

/// The file being read: its name (for messages) and text (for line numbers).
pub struct SceneText<'a> {
    pub file: &'a Path,
    pub text: &'a str,
}

impl<'a> SceneText<'a> {
    /// The document, or its syntax error at its line and column.
    pub fn parse(&self) -> Result<Spanned<DeTable<'a>>> {
        DeTable::parse(self.text).map_err(|e| {
            let span = e.span().unwrap_or(0..0);
            self.error(span, "(syntax)", e.message().trim_end().to_owned())
        })
    }

    /// 1-based line and column (in characters) of a byte offset.
    pub fn line_column(&self, offset: usize) -> (usize, usize) {
        crate::files::line_column(self.text, offset)
    }

    pub fn error(&self, span: Range<usize>, field: &str, message: impl Into<String>) -> Error {
        let (line, column) = self.line_column(span.start);
        Error::Scene {
            file: self.file.to_path_buf(),
            line,
            column,
            field: field.to_owned(),
            message: message.into(),
        }
    }
}

/// A value at a key path.
#[derive(Clone)]
pub struct Field<'a> {
    pub src: &'a SceneText<'a>,
    pub path: String,
    pub value: &'a Spanned<DeValue<'a>>,
}

/// The kind of a value, for "expected …, found …" messages.
fn kind(v: &DeValue) -> &'static str {
    match v {
        DeValue::Boolean(_) => "a boolean",
        DeValue::Integer(_) => "an integer",
        DeValue::Float(_) => "a number",
        DeValue::String(_) => "a string",
        DeValue::Datetime(_) => "a date-time",
        DeValue::Array(_) => "an array",
        DeValue::Table(_) => "a table",
    }
}

impl<'a> Field<'a> {
    pub fn span(&self) -> Range<usize> {
        self.value.span()
    }

    pub fn error(&self, message: impl Into<String>) -> Error {
        self.src.error(self.span(), &self.path, message)
    }

    fn expected(&self, what: &str) -> Error {
        self.error(format!(
            "expected {what}, found {}",
            kind(self.value.get_ref())
        ))
    }

    pub fn str(&self) -> Result<&'a str> {
        match self.value.get_ref() {
            DeValue::String(s) => Ok(s),
            _ => Err(self.expected("a string")),
        }
    }

    pub fn bool(&self) -> Result<bool> {
        match self.value.get_ref() {
            DeValue::Boolean(b) => Ok(*b),
            _ => Err(self.expected("true or false")),
        }
    }

    /// A finite number (integer or float).
    pub fn number(&self) -> Result<f64> {
        let x = match self.value.get_ref() {
            DeValue::Integer(i) => self.int(i)? as f64,
            DeValue::Float(x) => x.as_str().parse().map_err(|_| self.expected("a number"))?,
            _ => return Err(self.expected("a number")),
        };
        if !x.is_finite() {
            return Err(self.error(format!("expected a finite number, found {x}")));
        }
        // The renderers compute in f32: a value beyond its range would be
        // ±∞ there, a tiny one 0 (or subnormal).
        if x.abs() > f32::MAX as f64 || (x != 0.0 && x.abs() < f32::MIN_POSITIVE as f64) {
            return Err(self.error(format!(
                "{x:e} is outside the range of f32: a number must be 0 or of a size within [1.2e-38, 3.4e38]"
            )));
        }
        Ok(x)
    }

    /// A finite number that passes `ok`, described by `rule` otherwise.
    pub fn number_where(&self, ok: impl Fn(f64) -> bool, rule: &str) -> Result<f32> {
        let x = self.number()?;
        if !ok(x) {
            return Err(self.error(format!("{x} is out of range: {rule}")));
        }
        Ok(x as f32)
    }

    /// An integer in [lo, hi].
    pub fn integer(&self, lo: i64, hi: i64) -> Result<i64> {
        let DeValue::Integer(i) = self.value.get_ref() else {
            return Err(self.expected("an integer"));
        };
        let i = &self.int(i)?;
        if *i < lo || *i > hi {
            return Err(self.error(format!("{i} is out of range: must be in {lo}..={hi}")));
        }
        Ok(*i)
    }

    /// A TOML integer as an i64.
    fn int(&self, i: &DeInteger) -> Result<i64> {
        i64::from_str_radix(i.as_str(), i.radix())
            .map_err(|_| self.error(format!("the integer {i} does not fit in 64 bits")))
    }

    pub fn array(&self) -> Result<&'a [Spanned<DeValue<'a>>]> {
        match self.value.get_ref() {
            DeValue::Array(a) => Ok(a),
            _ => Err(self.expected("an array")),
        }
    }

    /// Exactly `N` finite numbers.
    pub fn numbers<const N: usize>(&self) -> Result<[f32; N]> {
        let a = self.array()?;
        if a.len() != N {
            return Err(self.error(format!("expected {N} numbers, found {}", a.len())));
        }
        let mut out = [0.0; N];
        for (i, v) in a.iter().enumerate() {
            let f = Field {
                src: self.src,
                path: self.path.clone(),
                value: v,
            };
            out[i] = f.number()? as f32;
        }
        Ok(out)
    }

    /// Three numbers, each within ±[`EXTENT`].
    pub fn vec3(&self) -> Result<Vec3> {
        let v = self.numbers::<3>()?;
        if let Some(x) = v.iter().find(|x| x.abs() as f64 > EXTENT) {
            return Err(self.error(format!("{x:e} is beyond ±{EXTENT:e}: {EXTENT_RULE}")));
        }
        Ok(Vec3::from(v))
    }

    /// A colour: `[r, g, b]` or one number for all three channels, each at
    /// least 0 and, if `max` is given, at most `max`.
    pub fn color(&self, max: Option<f64>) -> Result<Rgb> {
        let c = match self.value.get_ref() {
            DeValue::Integer(_) | DeValue::Float(_) => Rgb::gray(self.number()? as f32),
            DeValue::Array(_) => Rgb::from(self.numbers::<3>()?),
            _ => return Err(self.expected("a colour ([r, g, b] or one number)")),
        };
        for v in c.to_array() {
            if v < 0.0 || max.is_some_and(|m| v as f64 > m) {
                let rule = match max {
                    Some(m) => format!("each channel must be in [0, {m}]"),
                    None => "each channel must be at least 0".to_owned(),
                };
                return Err(self.error(format!("{v} is out of range: {rule}")));
            }
        }
        Ok(c)
    }

    pub fn table(&self) -> Result<Table<'a>> {
        match self.value.get_ref() {
            DeValue::Table(entries) => Ok(Table::new(
                self.src,
                self.path.clone(),
                self.span(),
                entries,
            )),
            _ => Err(self.expected("a table")),
        }
    }

    /// An array of tables (`[[shape]]`), each with path `name[i]`.
    pub fn tables(&self) -> Result<Vec<Table<'a>>> {
        let a = self.array()?;
        a.iter()
            .enumerate()
            .map(|(i, value)| {
                Field {
                    src: self.src,
                    path: format!("{}[{i}]", self.path),
                    value,
                }
                .table()
            })
            .collect()
    }
}

/// A table being read.
pub struct Table<'a> {
    pub src: &'a SceneText<'a>,
    pub path: String,
    pub span: Range<usize>,
    entries: Vec<Entry<'a>>,
    paths: Vec<String>,
}

/// A key and its value.
type Entry<'a> = (&'a Spanned<DeString<'a>>, &'a Spanned<DeValue<'a>>);

impl<'a> Table<'a> {
    pub fn new(
        src: &'a SceneText<'a>,
        path: String,
        span: Range<usize>,
        entries: &'a DeTable<'a>,
    ) -> Self {
        let entries: Vec<Entry<'a>> = entries.iter().collect();
        let paths = entries
            .iter()
            .map(|(k, _)| {
                if path.is_empty() {
                    k.get_ref().to_string()
                } else {
                    format!("{path}.{}", k.get_ref())
                }
            })
            .collect();
        Self {
            src,
            path,
            span,
            entries,
            paths,
        }
    }

    /// The value at `key`, if present.
    pub fn get(&self, key: &str) -> Option<Field<'a>> {
        let i = self.entries.iter().position(|(k, _)| k.get_ref() == key)?;
        Some(Field {
            src: self.src,
            path: self.paths[i].clone(),
            value: self.entries[i].1,
        })
    }

    /// The value at `key`, or an error naming the missing key.
    pub fn require(&self, key: &str) -> Result<Field<'a>> {
        self.get(key).ok_or_else(|| {
            let field = if self.path.is_empty() {
                key.to_owned()
            } else {
                format!("{}.{key}", self.path)
            };
            self.src
                .error(self.span.clone(), &field, "missing required field")
        })
    }

    /// Rejects any key not in `accepted`, naming the accepted ones.
    pub fn only(&self, accepted: &[&str]) -> Result<()> {
        for (i, (key, _)) in self.entries.iter().enumerate() {
            if !accepted.contains(&key.get_ref().as_ref()) {
                return Err(self.src.error(
                    key.span(),
                    &self.paths[i],
                    format!(
                        "unknown field `{}`; expected one of: {}",
                        key.get_ref(),
                        accepted.join(", ")
                    ),
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with_table<T>(text: &str, f: impl FnOnce(&Table) -> T) -> T {
        let src = SceneText {
            file: Path::new("t.toml"),
            text,
        };
        let root = src.parse().unwrap();
        f(&Table::new(
            &src,
            String::new(),
            root.span(),
            root.get_ref(),
        ))
    }

    fn error_of(e: Error) -> (usize, usize, String, String) {
        match e {
            Error::Scene {
                line,
                column,
                field,
                message,
                ..
            } => (line, column, field, message),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn values_keep_their_spans_and_tables_their_order() {
        let text = "b = 1\na = [1.5, \"x\", 0x10]\n[t]\nc = 2000-01-01\nd = 99999999999999999999\n";
        with_table(text, |top| {
            let a = top.get("a").unwrap();
            assert_eq!(&text[a.span()], "[1.5, \"x\", 0x10]");
            let items = a.array().unwrap();
            assert_eq!(&text[items[1].span()], "\"x\"");
            let field = |i: usize| Field {
                src: top.src,
                path: format!("a[{i}]"),
                value: &items[i],
            };
            assert_eq!(field(0).number().unwrap(), 1.5);
            assert_eq!(field(2).integer(0, 100).unwrap(), 16);
            // Unknown keys are reported in the order of the file.
            let (line, column, field, message) = error_of(top.only(&["t"]).unwrap_err());
            assert_eq!((line, column, field.as_str()), (1, 1, "b"));
            assert!(message.contains("unknown field `b`"), "{message}");
            let t = top.require("t").unwrap().table().unwrap();
            let (line, column, field, message) =
                error_of(t.get("c").unwrap().number().unwrap_err());
            assert_eq!((line, column, field.as_str()), (4, 5, "t.c"));
            assert!(message.contains("found a date-time"), "{message}");
            let (line, _, field, message) =
                error_of(t.get("d").unwrap().integer(0, 10).unwrap_err());
            assert_eq!((line, field.as_str()), (5, "t.d"));
            assert!(message.contains("does not fit in 64 bits"), "{message}");
        });
    }

    #[test]
    fn syntax_errors_and_duplicate_keys_have_a_line() {
        for (text, want) in [("x = 1\na = = 2\n", 2), ("a = 1\nb = 2\na = 3\n", 3)] {
            let src = SceneText {
                file: Path::new("t.toml"),
                text,
            };
            let (line, _, field, _) = error_of(src.parse().unwrap_err());
            assert_eq!((line, field.as_str()), (want, "(syntax)"), "{text:?}");
        }
    }
}

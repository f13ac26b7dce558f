//! Typed, checked access to a spanned TOML document. Every accessor knows the
//! key path and the span of what it reads, so every error it returns names the
//! file, line, column and field. [`Table::only`] rejects keys a table does
//! not accept, naming those it does.

use std::ops::Range;
use std::path::Path;

use glam::Vec3;
use toml::Spanned;

use super::doc::Value;
use crate::error::{Error, Result};
use crate::spectrum::Rgb;

/// The file being read: its name (for messages) and text (for line numbers).
pub struct SceneText<'a> {
    pub file: &'a Path,
    pub text: &'a str,
}

impl SceneText<'_> {
    /// 1-based line and column (in characters) of a byte offset.
    pub fn line_column(&self, offset: usize) -> (usize, usize) {
        let before = &self.text[..offset.min(self.text.len())];
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        (line, column)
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
    pub value: &'a Spanned<Value>,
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
            self.value.get_ref().kind()
        ))
    }

    pub fn str(&self) -> Result<&'a str> {
        match self.value.get_ref() {
            Value::Str(s) => Ok(s),
            _ => Err(self.expected("a string")),
        }
    }

    pub fn bool(&self) -> Result<bool> {
        match self.value.get_ref() {
            Value::Bool(b) => Ok(*b),
            _ => Err(self.expected("true or false")),
        }
    }

    /// A finite number (integer or float).
    pub fn number(&self) -> Result<f64> {
        let x = match self.value.get_ref() {
            Value::Int(i) => *i as f64,
            Value::Float(x) => *x,
            _ => return Err(self.expected("a number")),
        };
        if !x.is_finite() {
            return Err(self.error(format!("expected a finite number, found {x}")));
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
        let Value::Int(i) = self.value.get_ref() else {
            return Err(self.expected("an integer"));
        };
        if *i < lo || *i > hi {
            return Err(self.error(format!("{i} is out of range: must be in {lo}..={hi}")));
        }
        Ok(*i)
    }

    pub fn array(&self) -> Result<&'a [Spanned<Value>]> {
        match self.value.get_ref() {
            Value::Array(a) => Ok(a),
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

    pub fn vec3(&self) -> Result<Vec3> {
        self.numbers::<3>().map(Vec3::from)
    }

    /// A colour: `[r, g, b]` or one number for all three channels, each at
    /// least 0 and, if `max` is given, at most `max`.
    pub fn color(&self, max: Option<f64>) -> Result<Rgb> {
        let c = match self.value.get_ref() {
            Value::Int(_) | Value::Float(_) => Rgb::gray(self.number()? as f32),
            Value::Array(_) => Rgb::from(self.numbers::<3>()?),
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
            Value::Table(entries) => Ok(Table::new(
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
    entries: &'a [(Spanned<String>, Spanned<Value>)],
    paths: Vec<String>,
}

impl<'a> Table<'a> {
    pub fn new(
        src: &'a SceneText<'a>,
        path: String,
        span: Range<usize>,
        entries: &'a [(Spanned<String>, Spanned<Value>)],
    ) -> Self {
        let paths = entries
            .iter()
            .map(|(k, _)| {
                if path.is_empty() {
                    k.get_ref().clone()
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
            value: &self.entries[i].1,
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
            if !accepted.contains(&key.get_ref().as_str()) {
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

//! Parsers for command-line values shared by the subcommands.

use std::str::FromStr;

use strum::VariantNames;

/// `AxB` (or `AXB`): two whole numbers, e.g. an image size 640x480.
pub fn parse_pair(s: &str) -> Result<(u32, u32), String> {
    let (a, b) = s
        .split_once(['x', 'X'])
        .ok_or("expected AxB, e.g. 640x480")?;
    let n = |v: &str| {
        let v = v.trim();
        v.parse::<u32>().map_err(|_| {
            if !v.is_empty() && v.bytes().all(|b| b.is_ascii_digit()) {
                format!("`{v}` is too large (at most {})", u32::MAX)
            } else {
                format!("`{v}` is not a whole number")
            }
        })
    };
    Ok((n(a)?, n(b)?))
}

/// Names given as a comma-separated list on the command line, each turned
/// into its value; `None` alone when the list is empty.
pub fn parse_names<T>(
    flag: &str,
    given: &[String],
    from_name: impl Fn(&str) -> Option<T> + Copy,
    names: &[&str],
) -> Result<Vec<Option<T>>, String> {
    if given.is_empty() {
        return Ok(vec![None]);
    }
    given
        .iter()
        .map(|g| parse_name(flag, g, from_name, names).map(Some))
        .collect()
}

/// The value of the name given with `--flag`, one of `names`.
pub fn parse_name<T>(
    flag: &str,
    given: &str,
    from_name: impl Fn(&str) -> Option<T>,
    names: &[&str],
) -> Result<T, String> {
    from_name(given)
        .ok_or_else(|| format!("--{flag} {given}: expected one of: {}", names.join(", ")))
}

/// [`parse_name`] for one of the library's named choices.
pub fn parse_choice<T: FromStr + VariantNames>(flag: &str, given: &str) -> Result<T, String> {
    parse_name(flag, given, |s| s.parse().ok(), T::VARIANTS)
}

/// [`parse_names`] for the library's named choices.
pub fn parse_choices<T: FromStr + VariantNames>(
    flag: &str,
    given: &[String],
) -> Result<Vec<Option<T>>, String> {
    parse_names(flag, given, |s| s.parse().ok(), T::VARIANTS)
}

/// The most worker threads a command starts (more only cost time: a
/// thousand took seconds to start on a 16 × 16 image).
pub const MAX_THREADS: usize = 256;

/// `--threads T`: 1..=MAX_THREADS.
pub fn parse_threads(s: &str) -> Result<usize, String> {
    match s.parse::<usize>() {
        Ok(t) if (1..=MAX_THREADS).contains(&t) => Ok(t),
        _ => Err(format!(
            "expected a whole number of threads in 1..={MAX_THREADS}"
        )),
    }
}

/// A radiometric magnitude (a radiance, an intensity): finite and at least 0.
pub fn parse_magnitude(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(x) if x.is_finite() && x >= 0.0 => Ok(x),
        Ok(x) => Err(format!("{x}: must be a finite number of at least 0")),
        Err(_) => Err(format!("`{s}` is not a number")),
    }
}

/// `x,y,z`: three finite numbers.
pub fn parse_triple(s: &str) -> Result<[f64; 3], String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|c| {
            c.trim()
                .parse::<f64>()
                .map_err(|_| format!("`{c}` is not a number"))
        })
        .collect::<Result<_, _>>()?;
    let [x, y, z] = v[..] else {
        return Err(format!("expected x,y,z, found {} values", v.len()));
    };
    if !(x.is_finite() && y.is_finite() && z.is_finite()) {
        return Err("coordinates must be finite".into());
    }
    Ok([x, y, z])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pair_too_large_says_so() {
        assert_eq!(parse_pair("640x480"), Ok((640, 480)));
        assert_eq!(
            parse_pair("4294967296x1"),
            Err("`4294967296` is too large (at most 4294967295)".into())
        );
        assert_eq!(parse_pair("ax1"), Err("`a` is not a whole number".into()));
    }
}

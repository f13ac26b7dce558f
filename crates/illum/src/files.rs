//! Reading the files a user names (scenes, meshes, images, checkpoints):
//! regular files only, and at most [`MAX_INPUT_BYTES`] ([`MAX_TEXT_BYTES`]
//! for text), so that a device such as `/dev/zero` or a huge file is refused
//! at once rather than read until memory runs out.

use std::io::{Error, ErrorKind, Read};
use std::path::Path;

/// The largest file read: 4 GiB.
pub const MAX_INPUT_BYTES: u64 = 4 << 30;

/// The largest text file read (a scene, a list of direction pairs): 64 MiB
/// (a parsed TOML document takes several times its text).
pub const MAX_TEXT_BYTES: u64 = 64 << 20;

/// The bytes of the regular file at `path`; an error for anything else or
/// for a file larger than [`MAX_INPUT_BYTES`].
pub fn read_input(path: &Path) -> std::io::Result<Vec<u8>> {
    read_at_most(path, MAX_INPUT_BYTES)
}

/// [`read_input`] with a cap of `max` bytes.
fn read_at_most(path: &Path, max: u64) -> std::io::Result<Vec<u8>> {
    let file = std::fs::File::open(path)?;
    let meta = file.metadata()?;
    if !meta.is_file() {
        return Err(Error::new(ErrorKind::InvalidInput, "not a regular file"));
    }
    let too_large = || {
        Error::new(
            ErrorKind::InvalidInput,
            format!("larger than the {max} bytes a file of its kind may have"),
        )
    };
    if meta.len() > max {
        return Err(too_large());
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    // (Take one byte more than the cap: a file that grows is caught too.)
    file.take(max + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max {
        return Err(too_large());
    }
    Ok(bytes)
}

/// The text of the file at `path` (a regular file of at most
/// [`MAX_TEXT_BYTES`]), which must be UTF-8: an error at the line and
/// column of the first byte that is not.
pub fn read_text(path: &Path) -> crate::Result<String> {
    let bytes = read_at_most(path, MAX_TEXT_BYTES).map_err(|reason| crate::Error::Io {
        path: path.to_path_buf(),
        reason,
    })?;
    String::from_utf8(bytes).map_err(|e| {
        let bytes = e.as_bytes();
        let at = e.utf8_error().valid_up_to();
        let before = std::str::from_utf8(&bytes[..at]).expect("valid up to `at`");
        let (line, column) = line_column(before, at);
        crate::Error::Scene {
            file: path.to_path_buf(),
            line,
            column,
            field: "(encoding)".into(),
            message: format!(
                "byte 0x{:02x} is not UTF-8: the file must be UTF-8 text",
                bytes[at]
            ),
        }
    })
}

/// 1-based line and column (in characters) of byte `offset` of `text`.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let mut end = offset.min(text.len());
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    let before = &text[..end];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn devices_and_folders_are_refused_and_files_read() {
        if Path::new("/dev/zero").exists() {
            let e = read_input(Path::new("/dev/zero")).unwrap_err();
            assert_eq!(e.to_string(), "not a regular file");
        }
        let dir = std::env::temp_dir().join(format!("illum-files-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        assert_eq!(
            read_input(&dir).unwrap_err().to_string(),
            "not a regular file"
        );
        let file = dir.join("f.txt");
        std::fs::write(&file, b"abc").unwrap();
        assert_eq!(read_input(&file).unwrap(), b"abc");
        assert_eq!(
            read_at_most(&file, 2).unwrap_err().to_string(),
            "larger than the 2 bytes a file of its kind may have"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

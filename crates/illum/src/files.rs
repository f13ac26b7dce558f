//! Reading the files a user names (scenes, meshes, images, checkpoints):
//! regular files only, and at most [`MAX_INPUT_BYTES`], so that a device
//! such as `/dev/zero` or a huge file is refused at once rather than read
//! until memory runs out.

use std::io::{Error, ErrorKind, Read};
use std::path::Path;

/// The largest file read: 4 GiB.
pub const MAX_INPUT_BYTES: u64 = 4 << 30;

/// The bytes of the regular file at `path`; an error for anything else or
/// for a file larger than [`MAX_INPUT_BYTES`].
pub fn read_input(path: &Path) -> std::io::Result<Vec<u8>> {
    let file = std::fs::File::open(path)?;
    let meta = file.metadata()?;
    if !meta.is_file() {
        return Err(Error::new(ErrorKind::InvalidInput, "not a regular file"));
    }
    let too_large = || {
        Error::new(
            ErrorKind::InvalidInput,
            format!("larger than the {MAX_INPUT_BYTES} bytes a file may have"),
        )
    };
    if meta.len() > MAX_INPUT_BYTES {
        return Err(too_large());
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    // (Take one byte more than the cap: a file that grows is caught too.)
    file.take(MAX_INPUT_BYTES + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(too_large());
    }
    Ok(bytes)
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
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

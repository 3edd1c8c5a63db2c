//! Replace a file all at once: write a temporary file beside it, flush it to disk, then rename.
//!
//! A rename within one directory is atomic on POSIX file systems, so a reader sees either the old
//! file or the complete new one, never a truncated mix; if anything fails before the rename the
//! temporary file is removed and the old file is untouched.

use std::io::Write;
use std::path::Path;

use super::error::ImageIoError;

/// Write `bytes` to `path` atomically (temporary file in the same directory, then rename).
///
/// The new file gets the permissions of the file it replaces, or the usual `0666 & !umask` for a
/// new file (not the `0600` of a bare temporary file).
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), ImageIoError> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let mut builder = tempfile::Builder::new();
    builder.prefix(".toolkit-").suffix(".tmp");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(path)
            .map(|m| m.permissions().mode() & 0o7777)
            .unwrap_or(0o666);
        builder.permissions(std::fs::Permissions::from_mode(mode));
    }
    let mut tmp = builder
        .tempfile_in(dir)
        .map_err(|e| ImageIoError::write(path, e))?;
    tmp.write_all(bytes)
        .and_then(|()| tmp.as_file().sync_all())
        .map_err(|e| ImageIoError::write(path, e))?;
    tmp.persist(path)
        .map_err(|e| ImageIoError::write(path, e.error))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_existing_file_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out.bin");
        std::fs::write(&target, b"old").unwrap();
        write_atomically(&target, b"new contents").unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"new contents");
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 1, "only the target remains");
    }

    #[test]
    fn missing_directory_is_an_error_naming_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("no/such/dir/out.png");
        let err = write_atomically(&target, b"x").unwrap_err().to_string();
        assert!(
            err.contains("out.png") && err.contains("cannot write"),
            "{err}"
        );
    }
}

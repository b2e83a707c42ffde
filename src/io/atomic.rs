//! Atomic file writing: write to a temporary file beside the target, flush it to disk, then
//! rename it over the target, so a reader sees either the old file or the complete new one.

use crate::{Error, Result};
use std::fs::{self, File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Distinguishes temporary files of concurrent writers within one process.
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// Writes a file atomically.
///
/// `f` receives a buffered writer on a temporary file created in the same directory as
/// `path` (named `.<file name>.tmp-<pid>-<n>`, so the final rename never crosses file
/// systems). When `f` returns `Ok`, the buffer is flushed, the file is `fsync`ed and renamed
/// to `path`, replacing any existing file; on Unix the directory is then synced (best
/// effort). When `f` or any of these steps fails, the temporary file is removed and `path`
/// is left untouched: nothing partial is ever visible under `path`.
///
/// # Errors
/// [`Error::Io`] with `path` for an error from `f` or from creating, syncing or renaming the
/// file; [`Error::InvalidParameter`] if `path` has no file name.
///
/// # Example
/// ```
/// use gearscope::io::write_atomic;
/// let path = std::env::temp_dir().join(format!("gearscope-doc-atomic-{}.txt", std::process::id()));
/// write_atomic(&path, |w| w.write_all(b"hello\n")).unwrap();
/// assert_eq!(std::fs::read_to_string(&path).unwrap(), "hello\n");
/// // A failing writer leaves the previous content in place.
/// let err = write_atomic(&path, |w| {
///     w.write_all(b"partial")?;
///     Err(std::io::Error::other("disk full"))
/// });
/// assert!(err.is_err());
/// assert_eq!(std::fs::read_to_string(&path).unwrap(), "hello\n");
/// std::fs::remove_file(&path).unwrap();
/// ```
pub fn write_atomic(
    path: &Path,
    f: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<()> {
    let file_name = path.file_name().ok_or_else(|| {
        Error::invalid(
            "output path",
            format!("`{}` has no file name", path.display()),
        )
    })?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(file_name);
    tmp_name.push(format!(".tmp-{}-{n}", std::process::id()));
    let tmp = dir.join(tmp_name);

    let file = OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&tmp)
        .map_err(|e| Error::io(path, e))?;
    let result = write_and_sync(file, f).and_then(|()| fs::rename(&tmp, path));
    match result {
        Ok(()) => {
            sync_dir(&dir);
            Ok(())
        }
        Err(e) => {
            // Best effort: the error that matters is `e`.
            let _ = fs::remove_file(&tmp);
            Err(Error::io(path, e))
        }
    }
}

/// Runs the user's writer, flushes the buffer and syncs the file's data and metadata.
fn write_and_sync(
    file: File,
    f: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let mut w = BufWriter::with_capacity(1 << 16, file);
    f(&mut w)?;
    let file = w.into_inner().map_err(|e| e.into_error())?;
    file.sync_all()
}

/// Syncs a directory so the rename itself is durable (Unix only; errors ignored because some
/// file systems refuse to sync directories and the data is already safe).
fn sync_dir(dir: &Path) {
    #[cfg(unix)]
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
    #[cfg(not(unix))]
    let _ = dir;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp_dir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("gearscope-atomic-{tag}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn failure_leaves_no_file_and_no_temp() {
        let d = temp_dir("fail");
        let p = d.join("out.csv");
        let e = write_atomic(&p, |w| {
            w.write_all(&[b'x'; 200_000])?;
            Err(std::io::Error::other("boom"))
        })
        .unwrap_err();
        assert!(matches!(e, Error::Io { .. }), "{e:?}");
        assert_eq!(
            fs::read_dir(&d).unwrap().count(),
            0,
            "temp file left behind"
        );
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn replaces_existing_file_and_cleans_up() {
        let d = temp_dir("ok");
        let p = d.join("out.txt");
        fs::write(&p, "old").unwrap();
        write_atomic(&p, |w| w.write_all(b"new")).unwrap();
        assert_eq!(fs::read_to_string(&p).unwrap(), "new");
        assert_eq!(fs::read_dir(&d).unwrap().count(), 1);
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn missing_directory_is_an_io_error_with_the_path() {
        let p = std::env::temp_dir().join("gearscope-no-such-dir-xyz/out.txt");
        let e = write_atomic(&p, |w| w.write_all(b"x")).unwrap_err();
        assert!(e.to_string().contains("out.txt"), "{e}");
    }
}

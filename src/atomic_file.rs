//! Writing a file so that a failure never leaves half of it: the text goes to a temporary file beside the target
//! (`tempfile`), is flushed to disk, and only then takes the target's name, in one step that either keeps or replaces
//! an existing file as asked, so no other writer can slip in between a check and the rename. Used by `--output` and
//! by preset saving; the command line makes the temporary file before its work and an interrupt removes it.

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use tempfile::NamedTempFile;

use crate::interrupt::{self, Tracked};

/// Whether the write may replace a file that exists.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Existing {
    Keep,
    Replace,
}

/// Why a file was not written. The target is then as it was, and no temporary file is left.
#[derive(Debug, thiserror::Error)]
pub enum WriteError<E> {
    /// The target exists and [`Existing::Keep`] was asked.
    #[error("the file exists")]
    Exists,
    /// The caller's writer failed.
    #[error(transparent)]
    Write(E),
    #[error(transparent)]
    Io(#[from] std::io::Error),
}

/// An output file being made: until [`AtomicFile::write`] renames it into place it is a temporary file beside the
/// target, removed when dropped (a command that failed or was interrupted, see [`crate::interrupt`]), so the target
/// is never half-written. Made before long work, it stops the command at once when the folder cannot be written or
/// the target exists, not after a sweep.
pub struct AtomicFile {
    /// The target, a link that may be replaced followed.
    path: PathBuf,
    existing: Existing,
    kind: Kind,
}

enum Kind {
    /// A temporary file in the target's folder.
    Temporary {
        file: Tracked<NamedTempFile>,
        dir: PathBuf,
    },
    /// A target that exists and is not a regular file (a device such as /dev/null, a FIFO), written in place when it
    /// may be replaced: a rename would put a regular file where the device was. It is opened only to be written (a
    /// FIFO's opening waits for a reader).
    InPlace,
}

impl AtomicFile {
    /// A new temporary file beside `path` (in place for a special file, see [`Kind::InPlace`]), or
    /// [`WriteError::Exists`] if the target exists and `existing` is [`Existing::Keep`]. The rename checks that again,
    /// so no other writer can slip in between.
    pub fn create<E>(path: &Path, existing: Existing) -> Result<AtomicFile, WriteError<E>> {
        let named = path;
        let found = std::fs::symlink_metadata(path);
        if existing == Existing::Keep && found.is_ok() {
            return Err(WriteError::Exists);
        }
        // A link that may be replaced is followed, so the link stays and its target gets the text.
        let path = match found {
            Ok(meta) if meta.file_type().is_symlink() => std::fs::canonicalize(path)?,
            _ => path.to_path_buf(),
        };
        let target = std::fs::metadata(&path).ok();
        if let Some(meta) = &target {
            if meta.is_dir() {
                return Err(std::io::Error::from(std::io::ErrorKind::IsADirectory).into());
            }
            if !meta.is_file() {
                return Ok(AtomicFile {
                    path,
                    existing,
                    kind: Kind::InPlace,
                });
            }
        }
        let dir = path
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."))
            .to_path_buf();
        // Said of the folder, not of the temporary file that could not be made in it.
        if !dir.is_dir() {
            let shown = dir.display();
            let (kind, message) = match dir.exists() {
                true => (
                    std::io::ErrorKind::NotADirectory,
                    format!("{shown} is not a folder"),
                ),
                false => (
                    std::io::ErrorKind::NotFound,
                    format!("the folder {shown} does not exist"),
                ),
            };
            return Err(std::io::Error::new(kind, message).into());
        }
        let mut builder = tempfile::Builder::new();
        builder.prefix(".beamsep-").suffix(".tmp");
        // A new file gets the permissions `File::create` would give it (0666 less the umask), not tempfile's private
        // 0600; a file replaced keeps its own.
        #[cfg(unix)]
        builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
        let file = interrupt::track(named, || builder.tempfile_in(&dir))?;
        if let Some(old) = target {
            file.get().as_file().set_permissions(old.permissions())?;
        }
        Ok(AtomicFile {
            path,
            existing,
            kind: Kind::Temporary { file, dir },
        })
    }

    /// Writes what `write` produces, flushes it to disk and renames the temporary file to the target (failing with
    /// [`WriteError::Exists`] if the target exists and was to be kept), then syncs the folder so that the new name
    /// survives a crash.
    pub fn write<E>(
        self,
        write: impl FnOnce(&mut dyn Write) -> Result<(), E>,
    ) -> Result<(), WriteError<E>> {
        let AtomicFile {
            path,
            existing,
            kind,
        } = self;
        let (file, dir) = match kind {
            Kind::InPlace => {
                let mut out = BufWriter::new(std::fs::OpenOptions::new().write(true).open(&path)?);
                write(&mut out).map_err(WriteError::Write)?;
                out.flush()?;
                return Ok(());
            }
            Kind::Temporary { file, dir } => (file, dir),
        };
        let mut out = BufWriter::new(file.get().as_file());
        write(&mut out).map_err(WriteError::Write)?;
        out.into_inner().map_err(|e| e.into_error())?.sync_all()?;
        file.rename(|temporary| {
            let persisted = match existing {
                Existing::Keep => temporary.persist_noclobber(&path),
                Existing::Replace => temporary.persist(&path),
            };
            // A failed rename drops the temporary file here, which removes it.
            persisted.map(drop).map_err(|e| e.error)
        })
        .map_err(|e| match e.kind() {
            std::io::ErrorKind::AlreadyExists if existing == Existing::Keep => WriteError::Exists,
            _ => WriteError::Io(e),
        })?;
        sync_dir(&dir)?;
        Ok(())
    }
}

/// Writes `path` atomically with what `write` produces: [`AtomicFile::create`] then [`AtomicFile::write`].
pub fn write_atomically<E>(
    path: &Path,
    existing: Existing,
    write: impl FnOnce(&mut dyn Write) -> Result<(), E>,
) -> Result<(), WriteError<E>> {
    AtomicFile::create(path, existing)?.write(write)
}

/// Syncs a folder, so that a rename into it is on disk. Only Unix can open a folder to sync it.
fn sync_dir(dir: &Path) -> std::io::Result<()> {
    #[cfg(unix)]
    std::fs::File::open(dir)?.sync_all()?;
    #[cfg(not(unix))]
    let _ = dir;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> tempfile::TempDir {
        tempfile::Builder::new()
            .prefix(&format!("beamsep-atomic-{name}-"))
            .tempdir()
            .unwrap()
    }

    fn write_text(
        path: &Path,
        existing: Existing,
        text: &str,
    ) -> Result<(), WriteError<std::io::Error>> {
        write_atomically(path, existing, |out| out.write_all(text.as_bytes()))
    }

    #[test]
    fn a_failed_write_keeps_the_old_file_and_leaves_nothing() {
        let dir = scratch("fail");
        let target = dir.path().join("keep.txt");
        std::fs::write(&target, "old").unwrap();
        let result = write_atomically(&target, Existing::Replace, |out| {
            out.write_all(b"half")?;
            Err(std::io::Error::other("disk full"))
        });
        assert!(matches!(result, Err(WriteError::Write(_))));
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "old");
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            1,
            "no temporary file is left"
        );
        write_text(&target, Existing::Replace, "new").unwrap();
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
    }

    #[cfg(unix)]
    #[test]
    fn a_new_file_has_the_usual_permissions_and_a_replaced_one_keeps_its_own() {
        use std::os::unix::fs::PermissionsExt;
        let mode = |path: &Path| std::fs::metadata(path).unwrap().permissions().mode() & 0o777;
        let dir = scratch("mode");
        let usual = dir.path().join("usual");
        std::fs::File::create(&usual).unwrap();
        let target = dir.path().join("new.txt");
        write_text(&target, Existing::Keep, "new").unwrap();
        assert_eq!(mode(&target), mode(&usual), "as File::create makes it");
        std::fs::set_permissions(&target, std::fs::Permissions::from_mode(0o640)).unwrap();
        write_text(&target, Existing::Replace, "newer").unwrap();
        assert_eq!(mode(&target), 0o640);
    }

    /// `--output /dev/null --force` or a FIFO: the special file is written through and stays what it was; a rename
    /// would have put a regular file in its place (it once replaced this machine's /dev/null).
    #[cfg(unix)]
    #[test]
    fn a_fifo_is_written_through_not_replaced() {
        use std::os::unix::ffi::OsStrExt;
        let dir = scratch("fifo");
        let fifo = dir.path().join("pipe");
        let name = std::ffi::CString::new(fifo.as_os_str().as_bytes()).unwrap();
        // SAFETY: a valid NUL-terminated path; mkfifo has no other preconditions.
        assert_eq!(unsafe { libc::mkfifo(name.as_ptr(), 0o600) }, 0, "mkfifo");
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
        };
        write_text(&fifo, Existing::Replace, "through").unwrap();
        assert_eq!(reader.join().unwrap(), "through");
        let kind = std::fs::symlink_metadata(&fifo).unwrap().file_type();
        assert!(
            std::os::unix::fs::FileTypeExt::is_fifo(&kind),
            "still a FIFO"
        );
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[cfg(unix)]
    #[test]
    fn a_replaced_link_stays_a_link_to_the_new_text() {
        let dir = scratch("link");
        let target = dir.path().join("real.txt");
        let link = dir.path().join("link.txt");
        std::fs::write(&target, "old").unwrap();
        std::os::unix::fs::symlink(&target, &link).unwrap();
        assert!(matches!(
            write_text(&link, Existing::Keep, "new"),
            Err(WriteError::Exists)
        ));
        write_text(&link, Existing::Replace, "new").unwrap();
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
    }

    /// The command line makes its output before the work: a target that may not be replaced, or a folder in its
    /// place, is refused then; the temporary file exists from then on, and dropping the output removes it.
    #[test]
    fn an_output_made_before_the_work_is_refused_early_and_removed_when_dropped() {
        let dir = scratch("early");
        let taken = dir.path().join("taken.txt");
        std::fs::write(&taken, "old").unwrap();
        let create = |path: &Path, existing| AtomicFile::create::<std::io::Error>(path, existing);
        assert!(matches!(
            create(&taken, Existing::Keep),
            Err(WriteError::Exists)
        ));
        std::fs::create_dir(dir.path().join("folder")).unwrap();
        let Err(WriteError::Io(e)) = create(&dir.path().join("folder"), Existing::Replace) else {
            panic!("a folder cannot be replaced");
        };
        assert_eq!(e.kind(), std::io::ErrorKind::IsADirectory);
        let output = create(&dir.path().join("new.txt"), Existing::Keep).unwrap();
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            3,
            "with the temporary file"
        );
        drop(output);
        let mut names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        names.sort();
        assert_eq!(names, ["folder", "taken.txt"]);
        assert_eq!(std::fs::read_to_string(&taken).unwrap(), "old");
    }

    #[test]
    fn keeping_an_existing_file_refuses_and_leaves_it_whole() {
        let dir = scratch("keep");
        let target = dir.path().join("taken.txt");
        write_text(&target, Existing::Keep, "first").unwrap();
        assert!(matches!(
            write_text(&target, Existing::Keep, "second"),
            Err(WriteError::Exists)
        ));
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "first");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }
}

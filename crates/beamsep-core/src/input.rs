//! Reading the files a user hands in (a preset, a track profile, a saved sweep or run) with a bound on their size,
//! so that a wrong file (a 100 MB preset, `/dev/zero`, a log still being written) is refused with a message instead
//! of filling the memory. Each kind's bound is defined here once; README's "Bad input" table states them.

use std::io::Read;
use std::path::Path;

const MIB: u64 = 1024 * 1024;

/// What a file is read as, which decides the most bytes it may hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InputKind {
    /// A preset (TOML): the largest built-in one is a few kB; 16 MiB leaves room for long lists and comments.
    Preset,
    /// A track profile (CSV of x, r): 256 MiB is some 10⁷ rows, a 1 km track sampled every 0.1 mm.
    TrackProfile,
    /// A sweep or run written as JSON by beamsep (`plot --sweep`, `tui --sweep`, `render --sweep`, `merge`).
    SavedResult,
}

impl InputKind {
    /// The most bytes a file of this kind may hold.
    pub const fn limit(self) -> u64 {
        match self {
            InputKind::Preset => 16 * MIB,
            InputKind::TrackProfile | InputKind::SavedResult => 256 * MIB,
        }
    }

    fn what(self) -> &'static str {
        match self {
            InputKind::Preset => "a preset",
            InputKind::TrackProfile => "a track profile",
            InputKind::SavedResult => "a saved sweep or run",
        }
    }
}

/// Why an input file was not read. The caller names the file.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    #[error(transparent)]
    Io(#[from] std::io::Error),
    /// `size` is None when the file is not a regular one (a pipe, a device) or grew while it was read: it held more
    /// than the limit, how much more is not known.
    #[error("{}", too_large(*.size, *.kind))]
    TooLarge { size: Option<u64>, kind: InputKind },
}

/// `300 MiB (314572800 bytes): more than the 256 MiB (268435456 bytes) a track profile may hold`.
fn too_large(size: Option<u64>, kind: InputKind) -> String {
    let limit = kind.limit();
    let bound = format!(
        "the {} ({limit} bytes) {} may hold",
        mib(limit),
        kind.what()
    );
    match size {
        Some(size) => format!("{} ({size} bytes): more than {bound}", mib(size)),
        None => format!("it holds more than {bound}"),
    }
}

/// A size in MiB, to one decimal where it is not whole.
fn mib(size: u64) -> String {
    let mib = size as f64 / MIB as f64;
    if size.is_multiple_of(MIB) {
        format!("{mib} MiB")
    } else {
        format!("{mib:.1} MiB")
    }
}

/// The text of the file at `path`, refused when it holds more than `kind`'s limit: a regular file by its length
/// before anything is read, and every file by a read that stops one byte past the limit (a pipe, a device, a file
/// that grows while it is read).
pub fn read_text(path: &Path, kind: InputKind) -> Result<String, InputError> {
    let limit = kind.limit();
    let file = std::fs::File::open(path)?;
    let metadata = file.metadata()?;
    let known = metadata.is_file().then_some(metadata.len());
    if let Some(size) = known.filter(|&size| size > limit) {
        return Err(InputError::TooLarge {
            size: Some(size),
            kind,
        });
    }
    let mut bytes = Vec::with_capacity(known.unwrap_or(0) as usize);
    file.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(InputError::TooLarge { size: None, kind });
    }
    String::from_utf8(bytes).map_err(|e| {
        let message = format!("the file is not UTF-8 text: {}", e.utf8_error());
        std::io::Error::new(std::io::ErrorKind::InvalidData, message).into()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A file one byte past the limit is refused from its length alone (the file is sparse: nothing is written or
    /// read), one at the limit is read whole.
    #[test]
    fn a_file_past_its_limit_is_refused_by_its_length() {
        let dir = std::env::temp_dir().join(format!("beamsep-input-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("big.toml");
        let file = std::fs::File::create(&path).unwrap();
        file.set_len(16 * MIB + 1).unwrap();
        let err = read_text(&path, InputKind::Preset).unwrap_err();
        assert_eq!(
            err.to_string(),
            "16.0 MiB (16777217 bytes): more than the 16 MiB (16777216 bytes) a preset may hold"
        );
        file.set_len(16 * MIB).unwrap();
        assert_eq!(
            read_text(&path, InputKind::Preset).unwrap().len() as u64,
            16 * MIB
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A device that never ends is read only to one byte past the limit, then refused.
    #[cfg(unix)]
    #[test]
    fn an_endless_stream_is_refused_at_its_limit() {
        let err = read_text(Path::new("/dev/zero"), InputKind::Preset).unwrap_err();
        assert_eq!(
            err.to_string(),
            "it holds more than the 16 MiB (16777216 bytes) a preset may hold"
        );
    }

    #[test]
    fn the_limits_are_those_readme_states() {
        assert_eq!(InputKind::Preset.limit(), 16 << 20);
        assert_eq!(InputKind::TrackProfile.limit(), 256 << 20);
        assert_eq!(InputKind::SavedResult.limit(), 256 << 20);
    }

    #[test]
    fn text_that_is_not_utf8_is_an_io_error() {
        let dir = std::env::temp_dir().join(format!("beamsep-utf8-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("bad.csv");
        std::fs::write(&path, b"0,\xff\n").unwrap();
        let err = read_text(&path, InputKind::TrackProfile).unwrap_err();
        assert!(
            matches!(err, InputError::Io(ref e) if e.kind() == std::io::ErrorKind::InvalidData)
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

//! A folder of its own for a test, under the system's temporary folder, removed when dropped (a `tempfile::TempDir`
//! whose name says which test made it). Shared by the test files that run the binary in a folder: each includes it
//! with `#[path = "common/scratch.rs"] mod scratch;` and uses what it needs of it.
#![allow(dead_code)]

use std::path::Path;

pub struct Scratch(tempfile::TempDir);

impl Scratch {
    /// `beamsep-PREFIX-NAME-` and a unique suffix.
    pub fn new(prefix: &str, name: &str) -> Scratch {
        let dir = tempfile::Builder::new()
            .prefix(&format!("beamsep-{prefix}-{name}-"))
            .tempdir()
            .expect("a temporary folder");
        Scratch(dir)
    }

    pub fn path(&self) -> &Path {
        self.0.path()
    }

    /// The names in the folder, sorted.
    pub fn names(&self) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(self.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    /// Writes a file in the folder and returns its name (relative to the folder, where the binary runs).
    pub fn write(&self, name: &str, text: &str) -> String {
        std::fs::write(self.path().join(name), text).unwrap();
        name.to_string()
    }
}

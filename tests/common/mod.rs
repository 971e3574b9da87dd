//! What several test files share: keeping a generated section of README.md in sync with the program.

use std::path::PathBuf;

/// Checks that the part of README.md between the `start` and `end` markers is `expected`; with
/// `BEAMSEP_UPDATE_README` set it writes `expected` there instead. `test` names the test file that regenerates it.
pub fn readme_section_matches(start: &str, end: &str, expected: &str, what: &str, test: &str) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("README.md");
    let readme = std::fs::read_to_string(&path).expect("README.md is readable");
    let (Some(from), Some(to)) = (readme.find(start), readme.find(end)) else {
        panic!("README.md has no {what} markers ({start} … {end})");
    };
    if &readme[from + start.len()..to] == expected {
        return;
    }
    if std::env::var_os("BEAMSEP_UPDATE_README").is_some() {
        let updated = format!("{}{start}{expected}{}", &readme[..from], &readme[to..]);
        std::fs::write(&path, updated).expect("README.md is writable");
    } else {
        panic!(
            "README's {what} differs from what the program makes; \
             run `BEAMSEP_UPDATE_README=1 cargo test --test {test}` and review the diff"
        );
    }
}

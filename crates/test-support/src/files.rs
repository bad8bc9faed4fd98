//! Scratch folders, folder listings and the workspace's folders, for the tests that run
//! `egait` or write files.

use std::path::{Path, PathBuf};

/// The workspace root (the folder holding `specs/` and `tests/robots/`).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().expect("the workspace root exists")
}

/// The shipped specs, `specs/` of the workspace.
pub fn specs_dir() -> PathBuf {
    workspace_root().join("specs")
}

/// The shipped spec `specs/<name>.ron`.
pub fn shipped_spec(name: &str) -> PathBuf {
    let path = specs_dir().join(format!("{name}.ron"));
    assert!(path.is_file(), "{} exists", path.display());
    path
}

/// The test robot `tests/robots/<path>`.
pub fn test_robot(path: &str) -> PathBuf {
    workspace_root().join("tests/robots").join(path).canonicalize().expect("robot exists")
}

/// The path of the scratch folder `<temp>/<prefix>-<pid>-<name>`, emptied (removed if it
/// was there) but not created: unique to this test process (`prefix`, one per test file) and
/// to one test (`name`).
pub fn scratch_path(prefix: &str, name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("{prefix}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// The scratch folder of [`scratch_path`], created empty.
pub fn scratch_dir(prefix: &str, name: &str) -> PathBuf {
    let dir = scratch_path(prefix, name);
    std::fs::create_dir_all(&dir).expect("the scratch folder is created");
    dir
}

/// The names in `dir`, sorted.
pub fn sorted_names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("a folder entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scratch_folder_starts_empty_and_lists_sorted() {
        let dir = scratch_dir("egait-test-support", "listing");
        assert!(sorted_names(&dir).is_empty());
        for name in ["b", "a", "c"] {
            std::fs::write(dir.join(name), name).unwrap();
        }
        assert_eq!(sorted_names(&dir), ["a", "b", "c"]);
        let again = scratch_dir("egait-test-support", "listing");
        assert!(sorted_names(&again).is_empty(), "emptied on the next use");
        std::fs::remove_dir_all(&again).unwrap();
    }

    #[test]
    fn the_workspace_folders_are_found() {
        assert!(specs_dir().join("romeo_case1.ron").is_file());
        assert!(shipped_spec("romeo_case1").is_file());
        assert!(workspace_root().join("tests/robots").is_dir());
    }
}

//! What can be wrong with a spec, and what is only worth a warning. Every message names the
//! file, line and column, the field, the offending value and what would be accepted.

use egait_rbd::RbdError;
use std::fmt;
use std::path::{Path, PathBuf};

// The fields are boxed (`Box<str>`, `Box<Path>`) to keep `Result<_, SpecError>` small.

/// Which kind of URDF name a field refers to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NameKind {
    /// A link (or a frame: a link fixed to its parent).
    Link,
    /// A joint.
    Joint,
}

impl fmt::Display for NameKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            NameKind::Link => "link",
            NameKind::Joint => "joint",
        })
    }
}

/// Why a spec cannot be used. [`SpecError::exit_code`] is the `egait` exit code (2: bad
/// input).
#[derive(Debug, thiserror::Error)]
pub enum SpecError {
    /// The text is not RON, or does not have the spec's shape (unknown field, wrong type,
    /// unknown variant, missing field).
    #[error("{}:{line}:{column}: {}{message}; found {found}; accepted: {accepted}", .file.display(), field_prefix(.field.as_deref()))]
    Syntax {
        /// The spec file.
        file: Box<Path>,
        /// Line (1-based).
        line: usize,
        /// Column (1-based, in characters).
        column: usize,
        /// The field being written there (`steps[0].duration`), when it can be told.
        field: Option<Box<str>>,
        /// What is wrong.
        message: Box<str>,
        /// The offending token, quoted (or `end of file`).
        found: Box<str>,
        /// What would be accepted there.
        accepted: Box<str>,
    },
    /// A field's value is out of range or inconsistent with another field.
    #[error("{}:{line}:{column}: `{field}` = {value}: {message}; accepted: {accepted}", .file.display())]
    Field {
        /// The spec file.
        file: Box<Path>,
        /// Line of the field (1-based; its nearest written parent's if the field is defaulted).
        line: usize,
        /// Column (1-based, in characters).
        column: usize,
        /// The field path (`steps[1].duration`).
        field: Box<str>,
        /// The offending value as written (`-0.5`, `"TrunkYaw"`, `Cycloid (default)`).
        value: Box<str>,
        /// What is wrong.
        message: Box<str>,
        /// What would be accepted.
        accepted: Box<str>,
    },
    /// A field names a link or joint the robot does not have.
    #[error("{}:{line}:{column}: `{field}` = \"{name}\": the robot has no {kind} named `{name}`{}; accepted: one of {among}: {}", .file.display(), did_you_mean(.suggestion.as_deref()), .available.join(", "))]
    UnknownName {
        /// The spec file.
        file: Box<Path>,
        /// Line (1-based).
        line: usize,
        /// Column (1-based, in characters).
        column: usize,
        /// The field path (`soles.left`, `steps[0].upper_body[2]`).
        field: Box<str>,
        /// Link or joint.
        kind: NameKind,
        /// The name as written.
        name: Box<str>,
        /// The closest valid name, if one is close.
        suggestion: Option<Box<str>>,
        /// What the valid names are (`its links`, `its moving joints off the legs`).
        among: &'static str,
        /// Every valid name, in URDF order.
        available: Box<[String]>,
    },
    /// The spec file cannot be read.
    #[error("cannot read the spec file: {source}; accepted: a readable regular UTF-8 RON file of at most {} KiB", super::load::MAX_SPEC_BYTES >> 10)]
    Io {
        /// The file.
        path: Box<Path>,
        /// Why it cannot be read (missing, not a regular file, too large, not UTF-8).
        source: egait_rbd::text_file::TextFileError,
    },
    /// The robot the spec names cannot be loaded.
    #[error("{}:{line}:{column}: `robot` = {value}: cannot load the robot from {}: {source}; accepted: `Romeo` or `Urdf(\"path\")` naming a readable, valid URDF (relative to the spec's folder)", .file.display(), .urdf.display())]
    Robot {
        /// The spec file.
        file: Box<Path>,
        /// Line of the `robot` field (1-based).
        line: usize,
        /// Column (1-based, in characters).
        column: usize,
        /// The `robot` value as written.
        value: Box<str>,
        /// The URDF path tried (resolved against the spec's folder).
        urdf: Box<Path>,
        /// Why loading failed.
        source: Box<RbdError>,
    },
}

fn field_prefix(field: Option<&str>) -> String {
    match field {
        Some(f) if !f.is_empty() => format!("`{f}`: "),
        _ => String::new(),
    }
}

fn did_you_mean(suggestion: Option<&str>) -> String {
    suggestion.map(|s| format!(" (did you mean `{s}`?)")).unwrap_or_default()
}

impl SpecError {
    /// The `egait` exit code for this error: 2, bad input.
    pub fn exit_code(&self) -> u8 {
        2
    }

    /// The spec file the error is about.
    pub fn file(&self) -> &Path {
        match self {
            SpecError::Syntax { file, .. }
            | SpecError::Field { file, .. }
            | SpecError::UnknownName { file, .. }
            | SpecError::Robot { file, .. } => file,
            SpecError::Io { path, .. } => path,
        }
    }

    /// The field path the error is about, when known.
    pub fn field(&self) -> Option<&str> {
        match self {
            SpecError::Syntax { field, .. } => field.as_deref(),
            SpecError::Field { field, .. } | SpecError::UnknownName { field, .. } => Some(&**field),
            SpecError::Robot { .. } => Some("robot"),
            SpecError::Io { .. } => None,
        }
    }

    /// Line and column (1-based) in the spec file, when the error has a position.
    pub fn position(&self) -> Option<(usize, usize)> {
        match self {
            SpecError::Syntax { line, column, .. }
            | SpecError::Field { line, column, .. }
            | SpecError::UnknownName { line, column, .. }
            | SpecError::Robot { line, column, .. } => Some((*line, *column)),
            SpecError::Io { .. } => None,
        }
    }
}

/// Something legal but probably not what was meant.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SpecWarning {
    /// The spec file.
    pub file: PathBuf,
    /// Line of the field (1-based).
    pub line: usize,
    /// Column (1-based, in characters).
    pub column: usize,
    /// The field path.
    pub field: String,
    /// What is odd, and what happens.
    pub message: String,
}

impl fmt::Display for SpecWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}:{}: warning: `{}`: {}",
            self.file.display(),
            self.line,
            self.column,
            self.field,
            self.message
        )
    }
}

/// The closest of `names` to `name` (case-insensitive edit distance at most a third of its
/// length, at least 1), for "did you mean".
pub(crate) fn closest<'a>(name: &str, names: impl IntoIterator<Item = &'a str>) -> Option<String> {
    let lower = name.to_lowercase();
    let limit = (lower.chars().count() / 3).max(1);
    names
        .into_iter()
        .map(|n| (edit_distance(&lower, &n.to_lowercase()), n))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, n)| n.to_owned())
}

/// Levenshtein distance in characters (the names are short; inputs are cut at 64 chars).
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().take(64).collect();
    let b: Vec<char> = b.chars().take(64).collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut diag = row.first().copied().unwrap_or(0);
        if let Some(first) = row.first_mut() {
            *first = i + 1;
        }
        for (j, cb) in b.iter().enumerate() {
            let up = row.get(j + 1).copied().unwrap_or(usize::MAX);
            let left = row.get(j).copied().unwrap_or(usize::MAX);
            let cost = usize::from(ca != cb);
            let best = (diag + cost).min(up.saturating_add(1)).min(left.saturating_add(1));
            diag = up;
            if let Some(cell) = row.get_mut(j + 1) {
                *cell = best;
            }
        }
    }
    row.last().copied().unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggests_close_names() {
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(closest("TrunkYw", ["NeckYaw", "TrunkYaw"]), Some("TrunkYaw".into()));
        assert_eq!(closest("l_foot", ["l_sole", "r_sole"]), None);
        assert_eq!(closest("", ["a"]), Some("a".into()));
    }
}

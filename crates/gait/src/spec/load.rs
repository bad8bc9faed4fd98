//! Reading a spec file, loading the robot it names and validating the pair.

use super::error::{SpecError, SpecWarning};
use super::parse::parse_spec;
use super::source::{SourceMap, strip_bom};
use super::types::{GaitSpec, RobotSource};
use super::validate::validate;
use egait_rbd::text_file::read_text_file;
use egait_rbd::urdf::UrdfRobot;
use std::path::{Path, PathBuf};

/// The largest spec file read: 1 MiB (the shipped specs are 2-6 KiB). A bigger file, a
/// device (`/dev/urandom`), a FIFO or a folder is refused before any read.
pub const MAX_SPEC_BYTES: u64 = 1 << 20;

/// The shipped default gait (`specs/romeo_case1.ron`: the paper's Case I on ROMEO), run by
/// `egait run` without a spec.
// `specs/romeo_case1.ron` in this crate is a symlink to the repository's, so that
// `cargo package` ships it.
pub const DEFAULT_SPEC: &str = include_str!("../../specs/romeo_case1.ron");

/// The name [`DEFAULT_SPEC`] is known by in messages and outputs.
pub const DEFAULT_SPEC_NAME: &str = "romeo_case1.ron";

/// A spec ready to run: the spec (its `name` filled in), its robot and the warnings.
pub type LoadedSpec = (GaitSpec, UrdfRobot, Vec<SpecWarning>);

/// Reads, parses and validates the spec file at `path`, and loads its robot (`Romeo`: the
/// embedded ROMEO; `Urdf(p)`: `p` relative to the spec's folder). The spec's `name`
/// defaults to the file's stem.
///
/// ```
/// let specs = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../specs");
/// let (spec, robot, warnings) = egait_gait::spec::load_spec(&specs.join("romeo_case1.ron"))?;
/// assert_eq!(spec.name.as_deref(), Some("romeo_case1"));
/// assert_eq!(robot.name, "romeo");
/// assert!(warnings.is_empty());
/// # Ok::<(), egait_gait::spec::SpecError>(())
/// ```
pub fn load_spec(path: &Path) -> Result<LoadedSpec, SpecError> {
    let text =
        read_text_file(path, MAX_SPEC_BYTES).map_err(|source| SpecError::Io { path: path.into(), source })?;
    load(&text, path, path.parent().unwrap_or(Path::new("")))
}

/// Parses and validates spec text that has no file of its own (tests, [`DEFAULT_SPEC`]),
/// known as `name_for_errors` in messages; its `name` defaults to that name's stem, and a
/// relative `Urdf(p)` is resolved against that name's folder.
///
/// ```
/// use egait_gait::spec::{DEFAULT_SPEC, DEFAULT_SPEC_NAME, load_spec_str};
///
/// let (spec, _robot, _warnings) = load_spec_str(DEFAULT_SPEC, DEFAULT_SPEC_NAME)?;
/// assert_eq!(spec.name.as_deref(), Some("romeo_case1"));
///
/// let err = load_spec_str("(steps: [])", "inline.ron").unwrap_err();
/// assert_eq!(err.exit_code(), 2);
/// assert!(err.to_string().starts_with("inline.ron:1:2: `steps` = 0 steps"));
/// # Ok::<(), egait_gait::spec::SpecError>(())
/// ```
pub fn load_spec_str(text: &str, name_for_errors: &str) -> Result<LoadedSpec, SpecError> {
    let file = Path::new(name_for_errors);
    load(text, file, file.parent().unwrap_or(Path::new("")))
}

fn load(text: &str, file: &Path, folder: &Path) -> Result<LoadedSpec, SpecError> {
    let mut spec = parse_spec(text, file)?;
    let robot = load_robot(&spec, file, text, folder)?;
    let warnings = validate(&spec, &robot, file, text)?;
    if spec.name.is_none() {
        let stem = file.file_stem().map(|s| s.to_string_lossy().into_owned());
        spec.name = Some(stem.filter(|s| !s.is_empty()).unwrap_or_else(|| "gait".to_owned()));
    }
    Ok((spec, robot, warnings))
}

/// Loads the robot `spec.robot` names; a relative URDF path is taken from `folder`.
pub fn load_robot(spec: &GaitSpec, file: &Path, text: &str, folder: &Path) -> Result<UrdfRobot, SpecError> {
    let (result, urdf, value) = match &spec.robot {
        RobotSource::Romeo => (
            UrdfRobot::from_str(egait_rbd::robots::ROMEO_URDF),
            PathBuf::from("<embedded ROMEO>"),
            "Romeo".to_owned(),
        ),
        RobotSource::Urdf(p) => {
            let path = folder.join(p);
            // `from_file` reads with the size cap and the regular-file check: a URDF path
            // may name a device or a FIFO too.
            let robot = UrdfRobot::from_file(&path);
            (robot, path, format!("Urdf({p:?})"))
        }
    };
    result.map_err(|source| {
        let text = strip_bom(text);
        let found = SourceMap::new(text).find(text, "robot");
        let (line, column) = found.map_or((1, 1), |f| (f.at.line, f.at.column));
        SpecError::Robot {
            file: file.into(),
            line,
            column,
            value: value.into(),
            urdf: urdf.into(),
            source: Box::new(source),
        }
    })
}

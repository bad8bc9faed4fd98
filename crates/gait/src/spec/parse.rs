//! Parsing a spec's RON text, with errors that name the file, line, column and field.

use super::error::{SpecError, closest};
use super::fields::accepted;
use super::source::{
    LineCol, SourceMap, context_at, line_col, offset_of, render, skip_trivia, strip_bom, token_at,
};
use super::types::GaitSpec;
use crate::problem::SolverOptions;
use ron::error::{Error as RonError, SpannedError};
use ron::extensions::Extensions;
use std::path::Path;

/// Parses a gait spec (RON). Optional fields may be written bare (`foot_yaw_start: 0.17`)
/// or as `Some(0.17)`. In a walk (a spec with a `walk` block), the `solver` fields not
/// written take a walk's defaults ([`SolverOptions::walk`]).
///
/// Syntax and type errors carry the file, line and column, the field being written when it
/// can be told, the offending token and what would be accepted there. This only parses:
/// [`super::validate`] checks ranges and the robot's names.
///
/// ```
/// use egait_gait::problem::ReducedModel;
/// use egait_gait::spec::parse_spec;
/// use std::path::Path;
///
/// let text = "(steps: [(length: 0.3, width: 0.15, duration: 0.5, com_height: 0.65, swing_height: 0.05)])";
/// let spec = parse_spec(text, Path::new("walk.ron"))?;
/// assert_eq!(spec.model, ReducedModel::Essential);
///
/// let err = parse_spec("(model: Lipp, steps: [])", Path::new("walk.ron")).unwrap_err();
/// assert_eq!(
///     err.to_string(),
///     "walk.ron:1:9: `model`: unknown variant `Lipp` of ReducedModel (did you mean `Lip`?); \
///      found `Lipp`; accepted: `Essential` | `Lip`"
/// );
/// # Ok::<(), egait_gait::spec::SpecError>(())
/// ```
pub fn parse_spec(text: &str, file: &Path) -> Result<GaitSpec, SpecError> {
    let text = strip_bom(text);
    let options = ron::Options::default().with_default_extension(Extensions::IMPLICIT_SOME);
    let mut spec = options.from_str::<GaitSpec>(text).map_err(|e| translate(&e, text, file))?;
    walk_solver_defaults(&mut spec, text);
    Ok(spec)
}

/// A walk's solver settings default to [`SolverOptions::walk`] (its integrator tolerances and
/// residual), not to the periodic search's: the fields the text does not write are set so.
fn walk_solver_defaults(spec: &mut GaitSpec, text: &str) {
    if !spec.is_walk() {
        return;
    }
    let map = SourceMap::new(text);
    let written = |field: &str| map.find(text, field).is_some_and(|f| f.exact);
    let walk = SolverOptions::walk();
    let s = &mut spec.solver;
    for (field, slot, default) in [
        ("solver.rtol", &mut s.rtol, walk.rtol),
        ("solver.atol", &mut s.atol, walk.atol),
        ("solver.tolerance", &mut s.tolerance, walk.tolerance),
        ("solver.time_budget", &mut s.time_budget, walk.time_budget),
    ] {
        if !written(field) {
            *slot = default;
        }
    }
    if !written("solver.max_iterations") {
        s.max_iterations = walk.max_iterations;
    }
    if !written("solver.segments") {
        s.segments = walk.segments;
    }
}

/// `a` | `b` | `c`.
fn alternatives(names: &[&str]) -> String {
    if names.is_empty() {
        return "nothing here".to_owned();
    }
    names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(" | ")
}

fn join(container: &str, field: &str) -> String {
    if container.is_empty() { field.to_owned() } else { format!("{container}.{field}") }
}

fn did_you_mean(found: &str, names: &[&str]) -> String {
    closest(found, names.iter().copied()).map(|s| format!(" (did you mean `{s}`?)")).unwrap_or_default()
}

/// Turns one of ron's errors into a [`SpecError::Syntax`].
fn translate(e: &SpannedError, text: &str, file: &Path) -> SpecError {
    // ron's span may start on the whitespace before the offending token: point at the token.
    let ron_start = offset_of(text, e.span.start.line.max(1), e.span.start.col.max(1));
    let start = skip_trivia(text.as_bytes(), ron_start).min(text.len());
    let end = offset_of(text, e.span.end.line.max(1), e.span.end.col.max(1)).max(start);
    let LineCol { mut line, mut column } = line_col(text, start);
    let ctx = context_at(text, start);
    let here = render(&ctx.path());
    let container = render(&ctx.container());
    let mut found = token_at(text, start);
    // When the parser stopped at the end of the text, what it found is the end.
    let at_eof = text.get(end..).is_none_or(|rest| rest.trim().is_empty());
    let expecting = |what: &str, field: &str| {
        if field.is_empty() {
            what.to_owned()
        } else {
            format!("{what}; `{field}` takes {}", accepted(field))
        }
    };
    let (field, message, accept) = match &e.code {
        RonError::NoSuchStructField { expected, found: name, outer } => {
            let outer = outer.as_deref().unwrap_or("this struct");
            (
                join(&container, name),
                format!("unknown field `{name}` in {outer}{}", did_you_mean(name, expected)),
                format!("a field of {outer}: {}", alternatives(expected)),
            )
        }
        RonError::NoSuchEnumVariant { expected, found: name, outer } => {
            let outer = outer.as_deref().unwrap_or("this enum");
            (
                here.clone(),
                format!("unknown variant `{name}` of {outer}{}", did_you_mean(name, expected)),
                alternatives(expected),
            )
        }
        RonError::MissingStructField { field, outer } => {
            let path = join(&container, field);
            let outer = outer.as_deref().unwrap_or("this struct");
            (
                path.clone(),
                format!("missing field `{field}` in {outer}"),
                format!("`{field}: ...` before the closing `)`, with {}", accepted(&path)),
            )
        }
        RonError::DuplicateStructField { field, outer } => {
            let outer = outer.as_deref().unwrap_or("this struct");
            (
                join(&container, field),
                format!("field `{field}` given twice in {outer}"),
                "each field at most once".to_owned(),
            )
        }
        RonError::InvalidValueForType { expected, found: what } => {
            found = format!("{what} {found}");
            (here.clone(), format!("wrong kind of value, expected {expected}"), expecting(expected, &here))
        }
        RonError::ExpectedDifferentLength { expected, found: n } => {
            (container.clone(), format!("wrong number of elements ({n})"), expecting(expected, &container))
        }
        RonError::ExpectedFloat => (here.clone(), "expected a number".to_owned(), accepted(&here).to_owned()),
        RonError::FloatUnderscore | RonError::UnderscoreAtBeginning => (
            here.clone(),
            "misplaced `_` in a number".to_owned(),
            format!("a number such as 0.5 or -1e-3; `{here}` takes {}", accepted(&here)),
        ),
        RonError::ExpectedInteger | RonError::InvalidIntegerDigit { .. } => {
            (here.clone(), "expected a whole number".to_owned(), accepted(&here).to_owned())
        }
        RonError::IntegerOutOfBounds => {
            (here.clone(), "whole number out of range".to_owned(), accepted(&here).to_owned())
        }
        RonError::ExpectedBoolean => {
            (here.clone(), "expected `true` or `false`".to_owned(), accepted(&here).to_owned())
        }
        RonError::ExpectedString | RonError::ExpectedStringEnd | RonError::InvalidEscape(_) => {
            (here.clone(), "expected a string in double quotes".to_owned(), accepted(&here).to_owned())
        }
        RonError::ExpectedOption => (
            here.clone(),
            "expected an optional value".to_owned(),
            format!("`None`, `Some(value)` or the value; `{here}` takes {}", accepted(&here)),
        ),
        RonError::ExpectedComma => (
            here.clone(),
            "expected `,` after this value".to_owned(),
            expecting("`,` then the next item, or the closing `)` or `]`", &here),
        ),
        RonError::ExpectedArray => {
            (here.clone(), "expected a list `[...]`".to_owned(), accepted(&here).to_owned())
        }
        RonError::ExpectedStructLike | RonError::ExpectedNamedStructLike(_) => {
            (here.clone(), "expected `(`".to_owned(), accepted(&here).to_owned())
        }
        RonError::ExpectedDifferentStructName { expected, found: name } => (
            here.clone(),
            format!("wrong struct name `{name}`"),
            format!("`{expected}(...)` or `(...)`; `{here}` takes {}", accepted(&here)),
        ),
        RonError::ExpectedArrayEnd
        | RonError::ExpectedStructLikeEnd
        | RonError::ExpectedOptionEnd
        | RonError::ExpectedMapEnd => {
            let bracket = match e.code {
                RonError::ExpectedArrayEnd => "`]`",
                RonError::ExpectedMapEnd => "`}`",
                _ => "`)`",
            };
            (
                container.clone(),
                format!("expected the closing {bracket} (too many elements, or a missing `,` or bracket)"),
                expecting(&format!("{bracket}, or `,` and the next item"), &container),
            )
        }
        RonError::ExpectedIdentifier | RonError::SuggestRawIdentifier(_) | RonError::InvalidIdentifier(_)
            if ctx.awaiting_value() =>
        {
            (here.clone(), "expected a variant name, unquoted".to_owned(), accepted(&here).to_owned())
        }
        RonError::SuggestRawIdentifier(_) | RonError::InvalidIdentifier(_) => (
            container.clone(),
            "not a valid field name".to_owned(),
            expecting("a field name followed by `:` (or the closing `)`)", &container),
        ),
        RonError::ExpectedIdentifier => (
            container.clone(),
            "expected a field name".to_owned(),
            expecting("a field name followed by `:` (or the closing `)`)", &container),
        ),
        RonError::Eof => (
            here.clone(),
            "unexpected end of file".to_owned(),
            expecting("the rest of the spec: close every open `(` and `[`", &here),
        ),
        RonError::TrailingCharacters => (
            String::new(),
            "text after the end of the spec".to_owned(),
            "nothing but whitespace and comments after the spec's closing `)`".to_owned(),
        ),
        RonError::UnclosedBlockComment | RonError::UnclosedLineComment => {
            (here.clone(), "unclosed comment".to_owned(), "`*/` closing every `/*`".to_owned())
        }
        RonError::UnexpectedChar(c) => (
            here.clone(),
            format!("unexpected character {c:?}"),
            expecting("a value, a field name, `,`, `:` or a bracket", &here),
        ),
        RonError::ExceededRecursionLimit => (
            here.clone(),
            "brackets nested too deeply".to_owned(),
            "at most 128 nested brackets; a spec needs 5".to_owned(),
        ),
        other => (here.clone(), other.to_string(), accepted(&here).to_owned()),
    };
    let structural = !matches!(
        e.code,
        RonError::NoSuchStructField { .. }
            | RonError::NoSuchEnumVariant { .. }
            | RonError::DuplicateStructField { .. }
            | RonError::InvalidValueForType { .. }
            | RonError::IntegerOutOfBounds
    );
    if structural && at_eof && end > start {
        let lc = line_col(text, end);
        (line, column) = (lc.line, lc.column);
        found = "end of file".to_owned();
    }
    SpecError::Syntax {
        file: file.into(),
        line,
        column,
        field: if field.is_empty() { None } else { Some(field.into()) },
        message: message.into(),
        found: found.into(),
        accepted: accept.into(),
    }
}

//! Where things are in a spec's text: the line and column of a byte offset, the field path
//! at an offset (to name the field of one of ron's errors) and the position of a field path
//! (to place a validation error on the field's token).
//!
//! The scanner is a tolerant, iterative tokenizer of RON: it never fails and never panics,
//! whatever the text; on malformed text its paths are a best effort.

/// One step of a field path.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Component {
    /// A named field of a struct (or struct-like variant): `.duration`.
    Key(String),
    /// An element of a list: `[1]`.
    Index(usize),
    /// An element of a tuple (or tuple variant): `.0`.
    Tuple(usize),
}

/// Renders components as `steps[1].zmp.x.0`.
pub(crate) fn render(path: &[Component]) -> String {
    let mut out = String::new();
    for c in path {
        match c {
            Component::Key(k) => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(k);
            }
            Component::Index(i) => {
                out.push('[');
                out.push_str(&i.to_string());
                out.push(']');
            }
            Component::Tuple(i) => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(&i.to_string());
            }
        }
    }
    out
}

/// A bracket level of the scan.
#[derive(Clone, Debug)]
struct Frame {
    /// `(`, `[` or `{`.
    open: u8,
    /// The field being written in this struct, if any.
    key: Option<String>,
    /// Element index (commas seen at this level).
    index: usize,
    /// A `Some(...)` wrapper: adds no path component.
    transparent: bool,
    /// The current slot's value start was recorded.
    recorded: bool,
    /// Byte offset of the current key token.
    key_offset: Option<usize>,
}

impl Frame {
    fn new(open: u8, transparent: bool) -> Frame {
        Frame { open, key: None, index: 0, transparent, recorded: false, key_offset: None }
    }

    /// The path component of the current slot of this frame.
    fn component(&self) -> Option<Component> {
        if self.transparent {
            return None;
        }
        match self.open {
            b'(' => Some(match &self.key {
                Some(k) => Component::Key(k.clone()),
                None => Component::Tuple(self.index),
            }),
            _ => Some(Component::Index(self.index)),
        }
    }
}

/// Where one value is written.
#[derive(Clone, Debug)]
struct Entry {
    path: String,
    value_offset: usize,
    key_offset: Option<usize>,
}

/// The scanner's state at the point it stopped.
#[derive(Clone, Debug, Default)]
pub(crate) struct Context {
    frames: Vec<Frame>,
}

impl Context {
    /// The path of the slot being written where the scan stopped (`steps[0].duration`).
    pub(crate) fn path(&self) -> Vec<Component> {
        self.frames.iter().filter_map(Frame::component).collect()
    }

    /// Whether the scan stopped right after a `field:`, before its value.
    pub(crate) fn awaiting_value(&self) -> bool {
        self.frames.last().is_some_and(|f| f.key.is_some() && !f.recorded)
    }

    /// The path of the innermost struct (or list) being written, without its current field:
    /// where a missing or unknown field belongs (`steps[0]`).
    pub(crate) fn container(&self) -> Vec<Component> {
        let inner = self.frames.iter().rposition(|f| !f.transparent);
        match inner {
            Some(i) => self.frames.iter().take(i).filter_map(Frame::component).collect(),
            None => Vec::new(),
        }
    }
}

/// Positions of the values of a spec text, by field path.
#[derive(Clone, Debug, Default)]
pub(crate) struct SourceMap {
    entries: Vec<Entry>,
}

/// A position in the text, 1-based, the column counted in characters.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct LineCol {
    pub line: usize,
    pub column: usize,
}

/// Where a field path was found.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Found {
    /// Position of the field's key (or of its value when it has no key).
    pub at: LineCol,
    /// The field itself is written (false: a parent's position, the field is defaulted).
    pub exact: bool,
}

impl SourceMap {
    /// Scans `text` (without its byte-order mark, as [`strip_bom`] gives it).
    pub(crate) fn new(text: &str) -> SourceMap {
        let mut map = SourceMap::default();
        scan(text, usize::MAX, Some(&mut map.entries));
        map
    }

    /// The position of the field `path` (rendered as by [`render`]), or of its nearest written
    /// parent; `None` when nothing of it is written.
    pub(crate) fn find(&self, text: &str, path: &str) -> Option<Found> {
        let mut p = path;
        let mut exact = true;
        loop {
            if let Some(e) = self.entries.iter().find(|e| e.path == p) {
                let offset = e.key_offset.unwrap_or(e.value_offset);
                return Some(Found { at: line_col(text, offset), exact });
            }
            if p.is_empty() {
                return None;
            }
            exact = false;
            p = parent_path(p);
        }
    }
}

/// The text without a leading UTF-8 byte-order mark (which editors do not show, so the
/// columns of the first line match what the user sees).
pub(crate) fn strip_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// `steps[1].duration` -> `steps[1]` -> `steps` -> ``.
fn parent_path(path: &str) -> &str {
    match path.rfind(['.', '[']) {
        Some(i) => path.get(..i).unwrap_or(""),
        None => "",
    }
}

/// The scanner's context just before the first token that starts at or after `offset`.
pub(crate) fn context_at(text: &str, offset: usize) -> Context {
    scan(text, offset, None)
}

/// Byte offset of a 1-based (line, column in characters) position, clamped to the text.
pub(crate) fn offset_of(text: &str, line: usize, column: usize) -> usize {
    let mut start = 0;
    for _ in 1..line {
        match text.get(start..).and_then(|rest| rest.find('\n')) {
            Some(n) => start += n + 1,
            None => return text.len(),
        }
    }
    let rest = text.get(start..).unwrap_or("");
    let skip = column.saturating_sub(1);
    match rest.char_indices().nth(skip) {
        Some((i, _)) => start + i,
        None => text.len(),
    }
}

/// 1-based line and column (in characters) of a byte offset.
pub(crate) fn line_col(text: &str, offset: usize) -> LineCol {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = text.get(..offset).unwrap_or("");
    let line = 1 + before.matches('\n').count();
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = 1 + before.get(line_start..).map_or(0, |s| s.chars().count());
    LineCol { line, column }
}

/// The token that starts at (or contains) `offset`, for "found ..." in messages: a string
/// literal, a run of word characters (a number, a name), or one character; `end of file`
/// past the end. At most 40 characters.
pub(crate) fn token_at(text: &str, offset: usize) -> String {
    let bytes = text.as_bytes();
    let mut start = offset.min(bytes.len());
    while start < bytes.len() && bytes.get(start).is_some_and(|b| b.is_ascii_whitespace()) {
        start += 1;
    }
    if start >= bytes.len() {
        return "end of file".to_owned();
    }
    let word = |b: u8| b.is_ascii_alphanumeric() || matches!(b, b'_' | b'.' | b'+' | b'-') || b >= 0x80;
    let (from, to) = match bytes.get(start).copied() {
        Some(b'"') => {
            let end = string_end(bytes, start + 1, false, 0);
            (start, end)
        }
        Some(b) if word(b) => {
            let mut from = start;
            while from > 0 && bytes.get(from - 1).copied().is_some_and(word) {
                from -= 1;
            }
            let mut to = start;
            while to < bytes.len() && bytes.get(to).copied().is_some_and(word) {
                to += 1;
            }
            (from, to)
        }
        _ => (start, start + 1),
    };
    let mut from = from.min(bytes.len());
    while !text.is_char_boundary(from) {
        from -= 1;
    }
    let mut to = to.clamp(from, bytes.len());
    while !text.is_char_boundary(to) {
        to += 1;
    }
    let token = text.get(from..to).unwrap_or("?");
    let short: String = token.chars().take(40).collect();
    if short.len() < token.len() { format!("`{short}...`") } else { format!("`{short}`") }
}

/// End (exclusive) of a string whose body starts at `i`: escaped, or raw with `hashes`
/// `#` after its closing quote.
fn string_end(bytes: &[u8], mut i: usize, raw: bool, hashes: usize) -> usize {
    while let Some(&b) = bytes.get(i) {
        if b == b'\\' && !raw {
            i += 2;
            continue;
        }
        if b == b'"' {
            let closing = (1..=hashes).all(|k| bytes.get(i + k) == Some(&b'#'));
            if closing {
                return i + 1 + hashes;
            }
        }
        i += 1;
    }
    bytes.len()
}

fn is_ident_start(b: u8) -> bool {
    b.is_ascii_alphabetic() || b == b'_' || b >= 0x80
}

fn is_ident_continue(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_' || b >= 0x80
}

/// Skips whitespace and comments from byte `i`.
pub(crate) fn skip_trivia(bytes: &[u8], mut i: usize) -> usize {
    loop {
        match (bytes.get(i), bytes.get(i + 1)) {
            (Some(b), _) if b.is_ascii_whitespace() => i += 1,
            (Some(b'/'), Some(b'/')) => {
                while bytes.get(i).is_some_and(|&b| b != b'\n') {
                    i += 1;
                }
            }
            (Some(b'/'), Some(b'*')) => {
                let mut depth = 0usize;
                while i < bytes.len() {
                    match (bytes.get(i), bytes.get(i + 1)) {
                        (Some(b'/'), Some(b'*')) => {
                            depth += 1;
                            i += 2;
                        }
                        (Some(b'*'), Some(b'/')) => {
                            depth = depth.saturating_sub(1);
                            i += 2;
                            if depth == 0 {
                                break;
                            }
                        }
                        _ => i += 1,
                    }
                }
            }
            _ => return i,
        }
    }
}

/// Records the start of a value in the innermost frame (once per slot).
fn record(frames: &mut [Frame], offset: usize, entries: &mut Option<&mut Vec<Entry>>) {
    let Some(top) = frames.last_mut() else { return };
    if top.recorded {
        return;
    }
    top.recorded = true;
    let key_offset = top.key_offset;
    if let Some(entries) = entries.as_deref_mut() {
        let path = render(&frames.iter().filter_map(Frame::component).collect::<Vec<_>>());
        entries.push(Entry { path, value_offset: offset, key_offset });
    }
}

/// Scans `text` up to the first token at or after `stop`, recording value positions into
/// `entries` if given; returns the bracket context there.
fn scan(text: &str, stop: usize, mut entries: Option<&mut Vec<Entry>>) -> Context {
    let bytes = text.as_bytes();
    let mut frames: Vec<Frame> = Vec::new();
    // An identifier just read, waiting for `(`: `Some` makes a transparent frame.
    let mut pending_name: Option<bool> = None;
    let mut i = 0;
    loop {
        i = skip_trivia(bytes, i);
        if i >= bytes.len() || i >= stop {
            break;
        }
        let Some(&b) = bytes.get(i) else { break };
        let name_before = pending_name.take();
        match b {
            b'(' | b'[' | b'{' => {
                if name_before.is_none() {
                    record(&mut frames, i, &mut entries);
                }
                let transparent = b == b'(' && name_before == Some(true);
                frames.push(Frame::new(b, transparent));
                i += 1;
            }
            b')' | b']' | b'}' => {
                frames.pop();
                i += 1;
            }
            b',' => {
                if let Some(top) = frames.last_mut() {
                    top.index += 1;
                    top.key = None;
                    top.key_offset = None;
                    top.recorded = false;
                }
                i += 1;
            }
            b'#' if frames.is_empty() && bytes.get(i + 1) == Some(&b'!') => {
                // `#![enable(...)]`: skip the attribute.
                while bytes.get(i).is_some_and(|&b| b != b']') {
                    i += 1;
                }
                i += 1;
            }
            b'"' => {
                record(&mut frames, i, &mut entries);
                i = string_end(bytes, i + 1, false, 0);
            }
            b'\'' => {
                record(&mut frames, i, &mut entries);
                let mut j = i + 1;
                while let Some(&c) = bytes.get(j) {
                    j += if c == b'\\' { 2 } else { 1 };
                    if c == b'\'' {
                        break;
                    }
                }
                i = j;
            }
            b'r' | b'b'
                if matches!(
                    (bytes.get(i + 1), bytes.get(i + 2)),
                    (Some(b'"' | b'#'), _) | (Some(b'r'), Some(b'"' | b'#'))
                ) && !(b == b'b' && bytes.get(i + 1) == Some(&b'#')) =>
            {
                // Raw (r"..", r#".."#) and byte (b"..", br"..") strings, raw identifiers.
                record(&mut frames, i, &mut entries);
                let mut j = i + 1;
                let raw = b == b'r' || bytes.get(j) == Some(&b'r');
                if b == b'b' && bytes.get(j) == Some(&b'r') {
                    j += 1;
                }
                let mut hashes = 0;
                while bytes.get(j) == Some(&b'#') {
                    hashes += 1;
                    j += 1;
                }
                if bytes.get(j) == Some(&b'"') {
                    i = string_end(bytes, j + 1, raw, hashes);
                } else {
                    // `r#ident`.
                    i = j;
                    while bytes.get(i).copied().is_some_and(is_ident_continue) {
                        i += 1;
                    }
                }
            }
            b if is_ident_start(b) => {
                let start = i;
                while bytes.get(i).copied().is_some_and(is_ident_continue) {
                    i += 1;
                }
                let ident = text.get(start..i).unwrap_or("");
                let next = skip_trivia(bytes, i);
                let in_struct = frames.last().is_some_and(|f| f.open == b'(');
                if bytes.get(next) == Some(&b':') && in_struct {
                    if let Some(top) = frames.last_mut() {
                        top.key = Some(ident.to_owned());
                        top.key_offset = Some(start);
                        top.recorded = false;
                    }
                    i = next + 1;
                } else {
                    record(&mut frames, start, &mut entries);
                    if bytes.get(next) == Some(&b'(') {
                        pending_name = Some(ident == "Some");
                    }
                }
            }
            b if b.is_ascii_digit() || matches!(b, b'+' | b'-' | b'.') => {
                record(&mut frames, i, &mut entries);
                while bytes
                    .get(i)
                    .is_some_and(|&c| c.is_ascii_alphanumeric() || matches!(c, b'_' | b'.' | b'+' | b'-'))
                {
                    i += 1;
                }
            }
            _ => i += 1,
        }
    }
    Context { frames }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "// a spec\nGaitSpec(\n  name: \"x\",\n  steps: [\n    (length: 0.3, zmp: Fixed(0.0, 0.1)),\n    ( duration: -1.0, foot_yaw_start: Some(0.1), upper_body: [(\"TrunkYaw\", Ramp(1, 2))] ),\n  ],\n  soles: (left: Offset(link: \"l\", xyz: (1, 2, 3)), right: Frame(\"r\")),\n)\n";

    fn at(path: &str) -> (usize, usize) {
        let found = SourceMap::new(TEXT).find(TEXT, path).expect("found");
        assert!(found.exact, "{path} exact");
        (found.at.line, found.at.column)
    }

    #[test]
    fn finds_fields_by_path() {
        assert_eq!(at("name"), (3, 3));
        assert_eq!(at("steps"), (4, 3));
        assert_eq!(at("steps[0]"), (5, 5));
        assert_eq!(at("steps[0].length"), (5, 6));
        assert_eq!(at("steps[0].zmp.1"), (5, 35));
        assert_eq!(at("steps[1].duration"), (6, 7));
        assert_eq!(at("steps[1].foot_yaw_start"), (6, 23));
        assert_eq!(at("steps[1].upper_body[0].0"), (6, 64));
        assert_eq!(at("steps[1].upper_body[0].1.1"), (6, 84));
        assert_eq!(at("soles.left.xyz.2"), (8, 47));
        assert_eq!(at("soles.right.0"), (8, 65));
        let map = SourceMap::new(TEXT);
        let defaulted = map.find(TEXT, "steps[1].swing").expect("parent");
        assert!(!defaulted.exact);
        assert_eq!(defaulted.at, LineCol { line: 6, column: 5 });
    }

    #[test]
    fn context_names_the_field_at_an_offset() {
        let off = offset_of(TEXT, 6, 17);
        let ctx = context_at(TEXT, off);
        assert_eq!(render(&ctx.path()), "steps[1].duration");
        assert_eq!(render(&ctx.container()), "steps[1]");
        assert_eq!(token_at(TEXT, off), "`-1.0`");
        let off = offset_of(TEXT, 5, 13);
        assert_eq!(token_at(TEXT, off), "`0.3`");
    }

    #[test]
    fn positions_round_trip() {
        for (l, c) in [(1, 1), (3, 5), (6, 20), (9, 1)] {
            let lc = line_col(TEXT, offset_of(TEXT, l, c));
            assert_eq!((lc.line, lc.column), (l, c));
        }
        assert_eq!(offset_of(TEXT, 99, 1), TEXT.len());
        assert_eq!(token_at(TEXT, TEXT.len()), "end of file");
    }

    #[test]
    fn never_panics_on_odd_text() {
        for text in
            ["", "(", ")", "\"", "r#\"", "b'", "'\\", "/* /*", "é(ü: [", "#![", "r#", "((((]]]]", "a:b:c"]
        {
            let map = SourceMap::new(text);
            let _ = map.find(text, "steps[0].duration");
            for off in 0..=text.len() + 1 {
                let _ = render(&context_at(text, off).path());
                let _ = token_at(text, off);
                let _ = line_col(text, off);
            }
        }
    }
}

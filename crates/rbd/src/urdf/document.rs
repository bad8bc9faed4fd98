//! The XML layer of URDF reading: the text becomes a flat arena of elements, each with its
//! attributes and its line in the file, in one streaming pass (quick-xml) with no recursion,
//! so no input can overflow the stack.
//!
//! Refused here, before anything is interpreted: malformed XML (with the line of the
//! fault), nesting deeper than [`MAX_XML_DEPTH`], and xacro leftovers (`${...}`, `$(...)`,
//! `<xacro:...>` elements), which mean the file is a template that xacro has not expanded.
//! Element content is not kept: URDF puts every number in attributes. Names and attribute
//! values borrow from the text (only values with entities such as `&amp;` are copied), so a
//! 100,000-link file costs about one allocation per element.

use crate::error::RbdError;
use quick_xml::Reader;
use quick_xml::events::{BytesStart, Event};
use std::borrow::Cow;

/// The deepest element nesting accepted. A URDF is at most 5 or 6 levels deep
/// (`robot/link/collision/geometry/mesh`) and its extensions (Gazebo plugins, ROS
/// transmissions) a few more; deeper input is not a robot description.
pub const MAX_XML_DEPTH: usize = 64;

/// The most attributes accepted on one element. URDF elements carry a handful (`<inertia>`
/// has six, the most); Gazebo and ROS extensions a few more. The limit also bounds the
/// duplicate-attribute check and the attribute slots reserved per element.
pub const MAX_ATTRIBUTES: usize = 256;

/// The most elements reserved before parsing. The count of `<` in the text bounds the
/// element count but is no estimate of it (a file of `<` is no XML at all): beyond this, the
/// arena grows with the elements actually parsed. 65,536 elements (~5 MB) hold any robot
/// ever published without growing.
const MAX_RESERVED_ELEMENTS: usize = 1 << 16;

/// Up to this many attributes, duplicates are found by comparing each key with the earlier
/// ones (no allocation); beyond, through a hash set, so the check stays linear.
const DUPLICATE_SCAN_LIMIT: usize = 16;

/// One XML element.
#[derive(Debug)]
pub(crate) struct Element<'t> {
    /// Tag name as written (with any namespace prefix).
    pub name: Cow<'t, str>,
    /// Attributes in document order, values unescaped.
    pub attributes: Vec<(Cow<'t, str>, Cow<'t, str>)>,
    /// Line of the element's start tag (1-based).
    pub line: usize,
    /// Child elements, in document order (indices into [`Document::elements`]).
    pub children: Vec<usize>,
}

impl Element<'_> {
    /// The value of attribute `name`.
    pub fn attribute(&self, name: &str) -> Option<&str> {
        self.attributes.iter().find(|(k, _)| k == name).map(|(_, v)| &**v)
    }
}

/// A parsed XML document: element 0 is the root.
#[derive(Debug)]
pub(crate) struct Document<'t> {
    pub elements: Vec<Element<'t>>,
}

impl<'t> Document<'t> {
    /// The children of element `parent` named `name`.
    pub fn children_named<'d>(
        &'d self,
        parent: &'d Element<'t>,
        name: &'d str,
    ) -> impl Iterator<Item = &'d Element<'t>> {
        parent.children.iter().map(|&c| &self.elements[c]).filter(move |e| e.name == name)
    }
}

/// Turns byte offsets into 1-based line numbers, cheaply when offsets grow (as they do
/// while streaming), so that numbering the whole file costs one pass over it.
struct LineCounter<'t> {
    text: &'t [u8],
    offset: usize,
    line: usize,
}

impl LineCounter<'_> {
    fn line_at(&mut self, offset: usize) -> usize {
        let offset = offset.min(self.text.len());
        if offset < self.offset {
            self.offset = 0;
            self.line = 1;
        }
        self.line += self.text[self.offset..offset].iter().filter(|&&b| b == b'\n').count();
        self.offset = offset;
        self.line
    }
}

/// Parses `text` into a [`Document`], refusing malformed XML, nesting deeper than
/// [`MAX_XML_DEPTH`], xacro leftovers and a document without a root element.
pub(crate) fn parse(text: &str) -> Result<Document<'_>, RbdError> {
    let mut reader = Reader::from_str(text);
    let mut lines = LineCounter { text: text.as_bytes(), offset: 0, line: 1 };
    // One element per `<` at most: reserving avoids copying the arena as it grows, within a
    // cap so that memory follows what is parsed, not what the text could hold.
    let lt_count = text.bytes().filter(|&b| b == b'<').count();
    let mut elements: Vec<Element> = Vec::with_capacity(lt_count.min(MAX_RESERVED_ELEMENTS));
    // Open elements, innermost last.
    let mut open: Vec<usize> = Vec::new();
    loop {
        let start = reader.buffer_position() as usize;
        let event = match reader.read_event() {
            Ok(event) => event,
            Err(e) => {
                let line = lines.line_at(reader.error_position() as usize);
                return Err(RbdError::Xml { line, message: e.to_string() });
            }
        };
        match event {
            Event::Start(tag) | Event::Empty(tag) if open.is_empty() && !elements.is_empty() => {
                let line = lines.line_at(start);
                let name = String::from_utf8_lossy(tag.name().as_ref()).into_owned();
                return Err(RbdError::Xml {
                    line,
                    message: format!(
                        "element <{name}> after the end of the root element; a URDF has one <robot>"
                    ),
                });
            }
            Event::Start(ref tag) | Event::Empty(ref tag) => {
                let line = lines.line_at(start);
                let depth = open.len() + 1;
                if depth > MAX_XML_DEPTH {
                    return Err(RbdError::NestingTooDeep { depth, limit: MAX_XML_DEPTH, line });
                }
                let element = read_start_tag(text, tag, line)?;
                let index = elements.len();
                if let Some(&parent) = open.last() {
                    elements[parent].children.push(index);
                }
                elements.push(element);
                if matches!(event, Event::Start(_)) {
                    open.push(index);
                }
            }
            Event::End(_) => {
                open.pop();
            }
            Event::Text(t) => check_no_xacro(&String::from_utf8_lossy(&t), &mut lines, start)?,
            Event::CData(t) => check_no_xacro(&String::from_utf8_lossy(&t), &mut lines, start)?,
            Event::Eof => break,
            // Comments, declarations, processing instructions, DOCTYPE and entity references
            // in text carry nothing a URDF needs.
            _ => {}
        }
    }
    if let Some(&innermost) = open.last() {
        let e = &elements[innermost];
        return Err(RbdError::Xml {
            line: e.line,
            message: format!("element <{}> is never closed (the file ends first)", e.name),
        });
    }
    if elements.is_empty() {
        return Err(RbdError::Xml {
            line: 1,
            message: "no XML element found; a URDF is a <robot> element".into(),
        });
    }
    Ok(Document { elements })
}

fn read_start_tag<'t>(text: &'t str, tag: &BytesStart<'_>, line: usize) -> Result<Element<'t>, RbdError> {
    let xml_err = |message: String| RbdError::Xml { line, message };
    let name = borrow_text(text, tag.name().as_ref());
    if name.starts_with("xacro:") {
        return Err(RbdError::XacroLeftover { line, text: format!("<{name}>") });
    }
    // Sized once: one `=` per attribute (at least; values may hold more), within the limit.
    let equals = tag.attributes_raw().iter().filter(|&&b| b == b'=').count();
    let mut attributes = Vec::with_capacity(equals.min(MAX_ATTRIBUTES));
    // quick-xml's own duplicate check compares each key with every earlier one (quadratic
    // in the attribute count): off, and done by `first_repeated_key` in linear time.
    for attribute in tag.attributes().with_checks(false) {
        let attribute = attribute.map_err(|e| xml_err(format!("in <{name}>: {e}")))?;
        if attributes.len() == MAX_ATTRIBUTES {
            return Err(RbdError::TooManyAttributes {
                element: name.into_owned(),
                limit: MAX_ATTRIBUTES,
                line,
            });
        }
        let key = borrow_text(text, attribute.key.as_ref());
        let value = if attribute.value.contains(&b'&') {
            let unescaped = attribute
                .unescape_value()
                .map_err(|e| xml_err(format!("in <{name}>, attribute `{key}`: {e}")))?;
            Cow::Owned(unescaped.into_owned())
        } else {
            borrow_text(text, &attribute.value)
        };
        if let Some(found) = xacro_expression(&value) {
            return Err(RbdError::XacroLeftover { line, text: found.to_owned() });
        }
        attributes.push((key, value));
    }
    if let Some(key) = first_repeated_key(&attributes) {
        return Err(xml_err(format!("in <{name}>: attribute `{key}` is given twice; give it once")));
    }
    Ok(Element { name, attributes, line, children: Vec::new() })
}

/// The first key that repeats an earlier one, in time linear in the number of attributes.
fn first_repeated_key<'a>(attributes: &'a [(Cow<'_, str>, Cow<'_, str>)]) -> Option<&'a str> {
    if attributes.len() <= DUPLICATE_SCAN_LIMIT {
        return attributes
            .iter()
            .enumerate()
            .find(|(i, (key, _))| attributes[..*i].iter().any(|(earlier, _)| earlier == key))
            .map(|(_, (key, _))| &**key);
    }
    let mut seen = std::collections::HashSet::with_capacity(attributes.len());
    attributes.iter().map(|(key, _)| &**key).find(|&key| !seen.insert(key))
}

/// `bytes` as a slice of `text` when they are part of it (the parser hands out slices of
/// its input), else a copy: names and values then cost no allocation.
fn borrow_text<'t>(text: &'t str, bytes: &[u8]) -> Cow<'t, str> {
    let start = (bytes.as_ptr() as usize).wrapping_sub(text.as_ptr() as usize);
    match start.checked_add(bytes.len()) {
        Some(end) if end <= text.len() && text.is_char_boundary(start) && text.is_char_boundary(end) => {
            Cow::Borrowed(&text[start..end])
        }
        _ => Cow::Owned(String::from_utf8_lossy(bytes).into_owned()),
    }
}

fn check_no_xacro(text: &str, lines: &mut LineCounter<'_>, start: usize) -> Result<(), RbdError> {
    match xacro_expression(text) {
        None => Ok(()),
        Some(found) => {
            let at = start + text.find(found).unwrap_or(0);
            Err(RbdError::XacroLeftover { line: lines.line_at(at), text: found.to_owned() })
        }
    }
}

/// The first `${...}` or `$(...)` in `text` (up to its closing bracket, or the end of the
/// text), the two forms of xacro substitution.
fn xacro_expression(text: &str) -> Option<&str> {
    // A byte scan for `$` (rare in URDF text) rather than two substring searches: this runs
    // on every attribute value.
    let bytes = text.as_bytes();
    let begin = (0..bytes.len().saturating_sub(1))
        .find(|&i| bytes[i] == b'$' && matches!(bytes[i + 1], b'{' | b'('))?;
    let close = if bytes[begin + 1] == b'{' { '}' } else { ')' };
    let end = text[begin..].find(close).map_or(text.len(), |e| begin + e + 1);
    // Keep the message short when the expression is long or not closed.
    let end = (begin..=end.min(begin + 80)).rev().find(|&i| text.is_char_boundary(i)).unwrap_or(begin);
    Some(&text[begin..end])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Lines are counted from 1, across tags, comments and text.
    #[test]
    fn elements_carry_their_lines() {
        let doc =
            parse("<robot name=\"r\">\n<!-- a\ncomment -->\n  <link name=\"a\"/>\n<joint/></robot>").unwrap();
        let lines: Vec<(&str, usize)> = doc.elements.iter().map(|e| (&*e.name, e.line)).collect();
        assert!(doc.elements.iter().all(|e| matches!(e.name, Cow::Borrowed(_))), "names borrow the text");
        assert_eq!(lines, [("robot", 1), ("link", 4), ("joint", 5)]);
        assert_eq!(doc.elements[1].attribute("name"), Some("a"));
        assert_eq!(doc.elements[0].children, [1, 2]);
    }

    /// Both xacro forms are found in attributes and text, with their line.
    #[test]
    fn xacro_leftovers_are_found() {
        for (text, found, line) in [
            ("<robot>\n<link name=\"${prefix}_foot\"/></robot>", "${prefix}", 2),
            ("<robot>\n\n<a>$(find pkg)/x</a></robot>", "$(find pkg)", 3),
            ("<robot>\n<xacro:include filename=\"x\"/></robot>", "<xacro:include>", 2),
        ] {
            match parse(text) {
                Err(RbdError::XacroLeftover { text: t, line: l }) => {
                    assert_eq!((t.as_str(), l), (found, line))
                }
                other => panic!("{text}: {other:?}"),
            }
        }
        assert_eq!(xacro_expression("a $(x ${y}"), Some("$(x ${y}"));
    }

    /// An element with 200,000 attributes is refused at the limit, with its name and line,
    /// promptly: quick-xml's own duplicate check compared each key with every earlier one
    /// (~2e10 comparisons here, minutes to hours). The 20 s bound is generous; the measured
    /// time is milliseconds.
    #[test]
    fn an_element_with_200000_attributes_is_refused_quickly() {
        let attributes: String = (0..200_000).map(|i| format!(" a{i}=\"0\"")).collect();
        let text = format!("<robot>\n<link{attributes}/></robot>");
        let started = std::time::Instant::now();
        match parse(&text) {
            Err(RbdError::TooManyAttributes { element, limit: MAX_ATTRIBUTES, line: 2 }) => {
                assert_eq!(element, "link")
            }
            other => panic!("{other:?}"),
        }
        assert!(started.elapsed().as_secs() < 20, "took {:?}", started.elapsed());
        // At the limit, the element is read whole.
        let attributes: String = (0..MAX_ATTRIBUTES).map(|i| format!(" a{i}=\"{i}\"")).collect();
        let text = format!("<robot{attributes}/>");
        let doc = parse(&text).unwrap();
        assert_eq!(doc.elements[0].attributes.len(), MAX_ATTRIBUTES);
        assert_eq!(doc.elements[0].attribute("a255"), Some("255"));
    }

    /// A repeated attribute is still an XML error naming the key and the line, whether the
    /// element has few attributes (pairwise scan) or many (hash set), and wherever it is.
    #[test]
    fn repeated_attributes_are_refused() {
        let many: String = (0..100).map(|i| format!(" a{i}=\"0\"")).collect();
        for (tag, key) in [
            ("<link name=\"a\" name=\"b\"/>", "name"),
            (&*format!("<link a0=\"1\"{many}/>"), "a0"),
            (&*format!("<link{many} a99=\"1\"/>"), "a99"),
        ] {
            match parse(&format!("<robot>\n\n{tag}</robot>")) {
                Err(RbdError::Xml { line: 3, message }) => {
                    assert!(message.contains(&format!("`{key}`")) && message.contains("<link>"), "{message}")
                }
                other => panic!("{tag}: {other:?}"),
            }
        }
        assert_eq!(first_repeated_key(&[]), None);
    }

    /// Unclosed elements, unmatched end tags and a second root are XML errors with a line.
    #[test]
    fn malformed_documents_name_the_line() {
        for (text, line) in [
            ("<robot>\n<link>\n</robot>", 3),
            ("<robot>\n<link name=\"a\">", 2),
            ("<robot/>\n<robot/>", 2),
            ("", 1),
            ("<robot>\n</robot>\n</link>", 3),
        ] {
            match parse(text) {
                Err(RbdError::Xml { line: l, .. }) => assert_eq!(l, line, "{text:?}"),
                other => panic!("{text:?}: {other:?}"),
            }
        }
    }
}

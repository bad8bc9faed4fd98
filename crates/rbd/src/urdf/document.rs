//! The XML layer of URDF reading: the text becomes a flat arena of elements, each with its
//! attributes and its line in the file, in one streaming pass (quick-xml) with no recursion,
//! so no input can overflow the stack.
//!
//! Refused here, before anything is interpreted: malformed XML (with the line of the
//! fault), nesting deeper than [`MAX_XML_DEPTH`], and xacro leftovers (`${...}`, `$(...)`,
//! `<xacro:...>` elements), which mean the file is a template that xacro has not expanded.
//! Element content is not kept: URDF puts every number in attributes.

use crate::error::RbdError;
use quick_xml::Reader;
use quick_xml::events::{BytesStart, Event};

/// The deepest element nesting accepted. A URDF is at most 5 or 6 levels deep
/// (`robot/link/collision/geometry/mesh`) and its extensions (Gazebo plugins, ROS
/// transmissions) a few more; deeper input is not a robot description.
pub const MAX_XML_DEPTH: usize = 64;

/// One XML element.
#[derive(Debug)]
pub(crate) struct Element {
    /// Tag name as written (with any namespace prefix).
    pub name: String,
    /// Attributes in document order, values unescaped.
    pub attributes: Vec<(String, String)>,
    /// Line of the element's start tag (1-based).
    pub line: usize,
    /// Child elements, in document order (indices into [`Document::elements`]).
    pub children: Vec<usize>,
}

impl Element {
    /// The value of attribute `name`.
    pub fn attribute(&self, name: &str) -> Option<&str> {
        self.attributes.iter().find(|(k, _)| k == name).map(|(_, v)| v.as_str())
    }
}

/// A parsed XML document: element 0 is the root.
#[derive(Debug)]
pub(crate) struct Document {
    pub elements: Vec<Element>,
}

impl Document {
    /// The children of element `parent` named `name`.
    pub fn children_named<'d>(
        &'d self,
        parent: &'d Element,
        name: &'d str,
    ) -> impl Iterator<Item = &'d Element> {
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
pub(crate) fn parse(text: &str) -> Result<Document, RbdError> {
    let mut reader = Reader::from_str(text);
    let mut lines = LineCounter { text: text.as_bytes(), offset: 0, line: 1 };
    let mut elements: Vec<Element> = Vec::new();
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
                let element = read_start_tag(tag, line)?;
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

fn read_start_tag(tag: &BytesStart<'_>, line: usize) -> Result<Element, RbdError> {
    let xml_err = |message: String| RbdError::Xml { line, message };
    let name = std::str::from_utf8(tag.name().as_ref()).map_err(|e| xml_err(e.to_string()))?.to_owned();
    if name.starts_with("xacro:") {
        return Err(RbdError::XacroLeftover { line, text: format!("<{name}>") });
    }
    let mut attributes = Vec::new();
    for attribute in tag.attributes() {
        let attribute = attribute.map_err(|e| xml_err(format!("in <{name}>: {e}")))?;
        let key = std::str::from_utf8(attribute.key.as_ref()).map_err(|e| xml_err(e.to_string()))?.to_owned();
        let value = attribute
            .unescape_value()
            .map_err(|e| xml_err(format!("in <{name}>, attribute `{key}`: {e}")))?
            .into_owned();
        if let Some(text) = xacro_expression(&value) {
            return Err(RbdError::XacroLeftover { line, text: text.to_owned() });
        }
        attributes.push((key, value));
    }
    Ok(Element { name, attributes, line, children: Vec::new() })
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
    let begin = [text.find("${"), text.find("$(")].into_iter().flatten().min()?;
    let close = if text[begin + 1..].starts_with('{') { '}' } else { ')' };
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
        let lines: Vec<(&str, usize)> = doc.elements.iter().map(|e| (e.name.as_str(), e.line)).collect();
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

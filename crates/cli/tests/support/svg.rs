//! An SVG file read with a real XML parser (`quick-xml`): well-formed (every tag closed by
//! its own name), an `<svg>` root, its elements counted by name and its texts collected.

use quick_xml::Reader;
use quick_xml::events::Event;
use std::collections::HashMap;
use std::path::Path;

/// What a test looks at in an SVG.
pub struct Svg {
    /// How many elements of each name.
    pub elements: HashMap<String, usize>,
    /// The text of every `<text>` element, in document order.
    pub texts: Vec<String>,
}

/// Parses the SVG at `path`; panics (failing the test) unless it is well-formed XML with an
/// `<svg>` root element.
pub fn parse_svg(path: &Path) -> Svg {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut reader = Reader::from_str(&text);
    let mut elements = HashMap::<String, usize>::new();
    let mut texts = Vec::new();
    let (mut depth, mut root, mut in_text) = (0usize, None::<String>, false);
    loop {
        let event =
            reader.read_event().unwrap_or_else(|e| panic!("{}: not well-formed: {e}", path.display()));
        match event {
            Event::Start(e) => {
                let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                if depth == 0 {
                    root.get_or_insert(name.clone());
                }
                depth += 1;
                in_text = name == "text";
                if in_text {
                    texts.push(String::new());
                }
                *elements.entry(name).or_default() += 1;
            }
            Event::Empty(e) => {
                let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                if depth == 0 {
                    root.get_or_insert(name.clone());
                }
                *elements.entry(name).or_default() += 1;
            }
            Event::Text(t) if in_text => {
                let piece = t.decode().unwrap_or_else(|e| panic!("{}: {e}", path.display()));
                texts.last_mut().expect("inside a text").push_str(piece.trim());
            }
            Event::End(_) => {
                depth = depth.checked_sub(1).expect("an end tag closes an open one");
                in_text = false;
            }
            Event::Eof => break,
            _ => {}
        }
    }
    assert_eq!(depth, 0, "{}: every element is closed", path.display());
    assert_eq!(root.as_deref(), Some("svg"), "{}: the root element", path.display());
    Svg { elements, texts }
}

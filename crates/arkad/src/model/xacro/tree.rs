//! The documents xacro works on: an owned XML tree read with roxmltree, keeping each
//! element's qualified name as written (`xacro:macro`, `arkad:drive`) and its file and line,
//! and the URDF text written back out.
//!
//! xacro (a minidom program) matches its elements by the literal prefix `xacro:`, not by
//! namespace URI; keeping the names as written gives the same rule whatever URI the file binds
//! to the prefix (`http://ros.org/wiki/xacro`, `http://wiki.ros.org/xacro`, …).

use std::rc::Rc;

use roxmltree::Document;

use crate::error::{Error, Result};

/// Where an element was written: the file (as named in errors) and its 1-based line.
#[derive(Debug, Clone)]
pub(super) struct Loc {
    pub(super) source: Rc<str>,
    pub(super) line: usize,
}

impl Loc {
    /// An [`Error::Parse`] at this place.
    pub(super) fn err(&self, message: impl Into<String>) -> Error {
        Error::Parse {
            source_name: self.source.to_string(),
            line: Some(self.line),
            message: message.into(),
        }
    }
}

/// A node of the tree; comments and processing instructions are dropped on reading.
#[derive(Debug, Clone)]
pub(super) enum Node {
    Element(Element),
    Text(String),
}

/// An element: its qualified name, attributes in document order, children, and place.
#[derive(Debug, Clone)]
pub(super) struct Element {
    pub(super) name: String,
    pub(super) attrs: Vec<(String, String)>,
    pub(super) children: Vec<Node>,
    pub(super) loc: Loc,
}

impl Element {
    /// The value of attribute `name`.
    pub(super) fn attr(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }

    /// The number of nodes of this subtree and the bytes of its names and text: what a copy
    /// of it costs against the output caps.
    pub(super) fn size(&self) -> (usize, usize) {
        let mut nodes = 1;
        let mut bytes = self.name.len()
            + self
                .attrs
                .iter()
                .map(|(n, v)| n.len() + v.len() + 4)
                .sum::<usize>();
        for c in &self.children {
            match c {
                Node::Element(e) => {
                    let (n, b) = e.size();
                    nodes += n;
                    bytes += b;
                }
                Node::Text(t) => {
                    nodes += 1;
                    bytes += t.len();
                }
            }
        }
        (nodes, bytes)
    }
}

/// A parsed file: its root element and the namespace prefixes it declares (other than
/// `xacro`), which the output keeps on its root as xacro does.
pub(super) struct Parsed {
    pub(super) root: Element,
    pub(super) namespaces: Vec<(String, String)>,
}

/// Parses `text`, naming it `source` in errors (malformed XML at the line where the parser
/// stopped).
pub(super) fn parse(text: &str, source: &Rc<str>) -> Result<Parsed> {
    let options = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..Default::default()
    };
    let doc = Document::parse_with_options(text, options).map_err(|e| {
        let line = match e {
            roxmltree::Error::UnexpectedEndOfStream => text.lines().count().max(1),
            _ => e.pos().row as usize,
        };
        Error::Parse {
            source_name: source.to_string(),
            line: Some(line),
            message: format!("malformed XML: {e}"),
        }
    })?;
    let mut namespaces = Vec::new();
    for d in doc.descendants().filter(|n| n.is_element()) {
        for ns in d.namespaces() {
            let prefix = ns.name().unwrap_or("").to_string();
            if prefix != "xacro" && !namespaces.iter().any(|(p, _)| *p == prefix) {
                namespaces.push((prefix, ns.uri().to_string()));
            }
        }
    }
    let root = convert(&doc, doc.root_element(), text, source);
    Ok(Parsed { root, namespaces })
}

/// The owned copy of `node`, with names as written in `text`.
fn convert(doc: &Document, node: roxmltree::Node, text: &str, source: &Rc<str>) -> Element {
    let start = node.range().start;
    let name = text[start + 1..]
        .split(|c: char| c.is_whitespace() || c == '/' || c == '>')
        .next()
        .unwrap_or("")
        .to_string();
    let attrs = node
        .attributes()
        .map(|a| (text[a.range_qname()].to_string(), a.value().to_string()))
        .collect();
    let children = node
        .children()
        .filter_map(|c| {
            if c.is_element() {
                Some(Node::Element(convert(doc, c, text, source)))
            } else if c.is_text() {
                c.text().map(|t| Node::Text(t.to_string()))
            } else {
                None
            }
        })
        .collect();
    Element {
        name,
        attrs,
        children,
        loc: Loc {
            source: Rc::clone(source),
            line: doc.text_pos_at(start).row as usize,
        },
    }
}

/// Writes `root` as an XML document, with `namespaces` declared on the root element.
pub(super) fn write(root: &Element, namespaces: &[(String, String)]) -> String {
    let mut out = String::from("<?xml version=\"1.0\" ?>\n");
    let mut root = root.clone();
    for (prefix, uri) in namespaces.iter().rev() {
        let name = if prefix.is_empty() {
            "xmlns".to_string()
        } else {
            format!("xmlns:{prefix}")
        };
        if root.attr(&name).is_none() {
            root.attrs.insert(0, (name, uri.clone()));
        }
    }
    write_element(&root, &mut out);
    out.push('\n');
    out
}

fn write_element(e: &Element, out: &mut String) {
    out.push('<');
    out.push_str(&e.name);
    for (n, v) in &e.attrs {
        out.push(' ');
        out.push_str(n);
        out.push_str("=\"");
        escape(v, true, out);
        out.push('"');
    }
    if e.children.is_empty() {
        out.push_str("/>");
        return;
    }
    out.push('>');
    for c in &e.children {
        match c {
            Node::Element(child) => write_element(child, out),
            Node::Text(t) => escape(t, false, out),
        }
    }
    out.push_str("</");
    out.push_str(&e.name);
    out.push('>');
}

/// XML escapes; in attributes also quotes and the whitespace characters a parser would
/// otherwise normalise to spaces.
fn escape(text: &str, attribute: bool, out: &mut String) {
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' if attribute => out.push_str("&quot;"),
            '\n' if attribute => out.push_str("&#10;"),
            '\t' if attribute => out.push_str("&#9;"),
            '\r' => out.push_str("&#13;"),
            _ => out.push(c),
        }
    }
}

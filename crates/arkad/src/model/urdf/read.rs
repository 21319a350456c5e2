//! The XML layer of the reader: parsing the text into a document, finding URDF and arkad
//! elements in it, and errors that name the source and the 1-based line of an element.

use roxmltree::{Document, Node};

use super::ARKAD_NAMESPACE;
use crate::error::{Error, Result};

/// An element of the parsed document.
pub(super) type XmlNode<'a, 'input> = Node<'a, 'input>;

/// Parses `xml` into a document; DTDs are allowed because some exporters write one. A
/// malformed document is an [`Error::Parse`] at the line where the XML parser stopped (the
/// last line when the text ends too early, where roxmltree reports no position).
pub(super) fn parse_document<'input>(
    xml: &'input str,
    source_name: &str,
) -> Result<Document<'input>> {
    let options = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..Default::default()
    };
    Document::parse_with_options(xml, options).map_err(|e| {
        let line = match e {
            roxmltree::Error::UnexpectedEndOfStream => xml.lines().count().max(1),
            _ => e.pos().row as usize,
        };
        Error::Parse {
            source_name: source_name.to_string(),
            line: Some(line),
            message: format!("malformed XML: {e}"),
        }
    })
}

/// Reads the elements of one parsed URDF document. Every element kind has its own method, in
/// the file named after it (`links.rs`, `joints.rs`, …); this file holds what they share.
pub(super) struct Parser<'a, 'input> {
    doc: &'a Document<'input>,
    /// The name of the text in errors (a path, or a description such as `<built-in panda>`).
    pub(super) source: &'a str,
    /// The namespace of the `<robot>` element: URDF elements are those in it.
    ns: Option<&'a str>,
}

impl<'a, 'input> Parser<'a, 'input> {
    /// A parser of `doc`, whose errors name `source`.
    pub(super) fn new(doc: &'a Document<'input>, source: &'a str) -> Self {
        Self {
            doc,
            source,
            ns: doc.root_element().tag_name().namespace(),
        }
    }

    /// The 1-based line where `node` starts.
    pub(super) fn line(&self, node: XmlNode<'a, 'input>) -> usize {
        self.doc.text_pos_at(node.range().start).row as usize
    }

    /// An [`Error::Parse`] at the line of `node`.
    pub(super) fn err(&self, node: XmlNode<'a, 'input>, message: impl Into<String>) -> Error {
        Error::Parse {
            source_name: self.source.to_string(),
            line: Some(self.line(node)),
            message: message.into(),
        }
    }

    /// A URDF element called `name`.
    pub(super) fn is(&self, node: XmlNode<'a, 'input>, name: &str) -> bool {
        node.is_element()
            && node.tag_name().name() == name
            && node.tag_name().namespace() == self.ns
    }

    /// The first URDF child element called `name`.
    pub(super) fn child(
        &self,
        node: XmlNode<'a, 'input>,
        name: &str,
    ) -> Option<XmlNode<'a, 'input>> {
        node.children().find(|c| self.is(*c, name))
    }

    /// The URDF child elements called `name`, in document order.
    pub(super) fn children<'p>(
        &'p self,
        node: XmlNode<'a, 'input>,
        name: &'p str,
    ) -> impl Iterator<Item = XmlNode<'a, 'input>> + 'p {
        node.children().filter(move |c| self.is(*c, name))
    }

    /// The first arkad extension child element called `name`.
    pub(super) fn ext(&self, node: XmlNode<'a, 'input>, name: &str) -> Option<XmlNode<'a, 'input>> {
        node.children().find(|c| {
            c.is_element()
                && c.tag_name().name() == name
                && c.tag_name().namespace() == Some(ARKAD_NAMESPACE)
        })
    }

    /// The value of attribute `attr`, which must be present; `what` prefixes the error (the
    /// element being read, such as `joint 'j1': `).
    pub(super) fn required(
        &self,
        what: &str,
        node: XmlNode<'a, 'input>,
        attr: &str,
    ) -> Result<&'a str> {
        node.attribute(attr)
            .ok_or_else(|| self.missing(what, node, attr))
    }

    /// The error for a missing attribute `attr` of `node`.
    pub(super) fn missing(&self, what: &str, node: XmlNode<'a, 'input>, attr: &str) -> Error {
        self.err(
            node,
            format!(
                "{what}<{}> has no '{attr}' attribute",
                node.tag_name().name()
            ),
        )
    }
}

//! The `<disable_collisions link1 link2/>` elements of an SRDF (MoveIt's semantic robot
//! description): the link pairs its author declared never, or always, in contact, which the
//! checker leaves out as Pinocchio's `removeCollisionPairs` does. Only these elements are
//! read; groups, states and end effectors are other tools' business.

use std::path::Path;

use crate::error::{Error, Result};

/// The disabled link pairs of an SRDF document, in file order. `source_name` names the file
/// in errors, which give its line.
pub fn srdf_disabled_pairs(xml: &str, source_name: &str) -> Result<Vec<(String, String)>> {
    let parse_error = |line: Option<usize>, message: String| Error::Parse {
        source_name: source_name.to_string(),
        line,
        message,
    };
    let doc = roxmltree::Document::parse(xml).map_err(|e| {
        let pos = e.pos();
        parse_error(Some(pos.row as usize), e.to_string())
    })?;
    let mut pairs = Vec::new();
    for node in doc
        .descendants()
        .filter(|n| n.has_tag_name("disable_collisions"))
    {
        let line = doc.text_pos_at(node.range().start).row as usize;
        let link = |attr: &str| {
            node.attribute(attr)
                .filter(|v| !v.is_empty())
                .map(str::to_string)
                .ok_or_else(|| {
                    parse_error(Some(line), format!("<disable_collisions> has no '{attr}'"))
                })
        };
        pairs.push((link("link1")?, link("link2")?));
    }
    Ok(pairs)
}

/// [`srdf_disabled_pairs`] of the file at `path`.
pub fn read_srdf_disabled_pairs(path: impl AsRef<Path>) -> Result<Vec<(String, String)>> {
    let path = path.as_ref();
    let xml = std::fs::read_to_string(path).map_err(|e| Error::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    srdf_disabled_pairs(&xml, &path.display().to_string())
}

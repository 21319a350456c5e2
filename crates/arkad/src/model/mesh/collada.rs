//! COLLADA's `<asset><up_axis>` (COLLADA 1.4.1 specification, chapter 5, `<asset>`:
//! `X_UP`, `Y_UP` or `Z_UP`), which `mesh-loader` does not apply. The specification's default
//! is `Y_UP`, but robot description meshes are drawn in the link frame, Z up, and exporters
//! that mean Y up write the element; a file without it is read as Z up.

/// The axis a COLLADA file calls up.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum UpAxis {
    X,
    Y,
    Z,
}

impl UpAxis {
    /// A point of the file in the Z-up frame: the rotation that takes the file's up axis to
    /// +Z (Y up: +90° about x, `(x, y, z) → (x, −z, y)`; X up: −90° about y,
    /// `(x, y, z) → (−z, y, x)`), as assimp's `aiProcess` for COLLADA does.
    pub(super) fn to_z_up(self, p: [f64; 3]) -> [f64; 3] {
        let [x, y, z] = p;
        match self {
            UpAxis::Z => p,
            UpAxis::Y => [x, -z, y],
            UpAxis::X => [-z, y, x],
        }
    }
}

/// How much of the file's head is scanned for `<asset>`: it comes first in the document.
const HEAD: usize = 64 * 1024;

/// The `<unit meter>` of the document (1 when absent), and the document with that value
/// replaced by 1. `mesh-loader` scales the vertices by the unit but not the node translations
/// above them (a centimetre file with a translated node comes out wrong), so arkad reads the
/// file in its own units and scales the assembled vertices itself.
pub(super) fn unit(bytes: &[u8]) -> Result<(f64, Option<Vec<u8>>), String> {
    let head = &bytes[..bytes.len().min(HEAD)];
    let Some(tag) = find(head, b"<unit") else {
        return Ok((1.0, None));
    };
    let Some(end) = find(&head[tag..], b">").map(|e| tag + e) else {
        return Err("<unit> is not closed".into());
    };
    let Some(attr) = find(&head[tag..end], b"meter=").map(|a| tag + a + b"meter=".len()) else {
        return Ok((1.0, None));
    };
    let quote = head
        .get(attr)
        .copied()
        .filter(|q| *q == b'"' || *q == b'\'');
    let Some(q) = quote else {
        return Err("<unit meter> is not quoted".into());
    };
    let Some(close) = head[attr + 1..end]
        .iter()
        .position(|c| *c == q)
        .map(|c| attr + 1 + c)
    else {
        return Err("<unit meter> is not closed".into());
    };
    let text = String::from_utf8_lossy(&head[attr + 1..close]);
    let value: f64 = text
        .trim()
        .parse()
        .ok()
        .filter(|v: &f64| v.is_finite() && *v > 0.0)
        .ok_or_else(|| format!("<unit meter=\"{text}\"> is not a positive number"))?;
    let mut patched = Vec::with_capacity(bytes.len());
    patched.extend_from_slice(&bytes[..attr + 1]);
    patched.push(b'1');
    patched.extend_from_slice(&bytes[close..]);
    Ok((value, Some(patched)))
}

/// The first position of `needle` in `hay`.
fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}

/// The `<up_axis>` of the document (Z when absent); an unknown value is an error.
pub(super) fn up_axis(bytes: &[u8]) -> Result<UpAxis, String> {
    // The element is in the <asset> at the top of the file; scanning the text avoids parsing
    // a megabyte-sized document a second time.
    let head = &bytes[..bytes.len().min(HEAD)];
    let text = String::from_utf8_lossy(head);
    let Some(start) = text.find("<up_axis>") else {
        return Ok(UpAxis::Z);
    };
    let rest = &text[start + "<up_axis>".len()..];
    let Some(end) = rest.find("</up_axis>") else {
        return Err("<up_axis> is not closed".into());
    };
    match rest[..end].trim() {
        "Z_UP" => Ok(UpAxis::Z),
        "Y_UP" => Ok(UpAxis::Y),
        "X_UP" => Ok(UpAxis::X),
        other => Err(format!(
            "<up_axis>{other}</up_axis> is not X_UP, Y_UP or Z_UP"
        )),
    }
}

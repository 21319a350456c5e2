//! The xacro target: arkad's native xacro expansion of hostile text.

use arkad::model::urdf;
use arkad::model::xacro::{expand_xacro_str, XacroOptions};

use crate::model::check_model;
use crate::text;

/// Target `xacro`: [`expand_xacro_str`] on the input, with includes off (the fuzzer must not
/// read files), one substitution argument `fuzz=1`, and caps lowered so that each input runs
/// in milliseconds. Beyond "no panic, no hang": an expansion that succeeds stays within its
/// byte cap and is well-formed XML (the URDF reader never calls it malformed), and a model
/// that loads from it passes [`check_model`].
pub fn xacro(data: &[u8]) {
    let Some(source) = text(data) else { return };
    let mut options = XacroOptions::new().with_files(false).with_arg("fuzz", "1");
    options.max_nodes = 50_000;
    options.max_output_bytes = 4 << 20;
    options.max_steps = 1_000_000;
    let Ok(expansion) = expand_xacro_str(source, "fuzz.xacro", &options) else {
        return;
    };
    // The caps count names and values; the written text adds quotes, escapes and a header.
    assert!(
        expansion.len() <= 8 * options.max_output_bytes,
        "expansion of {} bytes beyond its cap",
        expansion.len()
    );
    match urdf::from_urdf_str(&expansion, "fuzz.urdf") {
        Ok(model) => check_model(&model),
        Err(e) => assert!(
            !e.to_string().contains("malformed XML"),
            "the expansion is not well-formed XML: {e}\n{expansion}"
        ),
    }
}

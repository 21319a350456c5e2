//! The workspace README and the crate README show the same Rust example.
//!
//! Only the crate README is doctested (`ReadmeDoctests` in `lib.rs`): the workspace README lies
//! outside the package, so the published crate could not include it. This check keeps the
//! example a reader sees on the repository's front page identical to the tested one.

/// The first fenced ```` ```rust ```` block of a Markdown text.
fn first_rust_block(markdown: &str) -> Option<String> {
    let start = markdown.find("```rust\n")? + "```rust\n".len();
    let len = markdown[start..].find("```")?;
    Some(markdown[start..start + len].to_string())
}

#[test]
fn workspace_and_crate_readmes_show_the_same_example() {
    let workspace = include_str!("../../../../README.md");
    let krate = include_str!("../../README.md");
    let a = first_rust_block(workspace).expect("the workspace README has a Rust example");
    let b = first_rust_block(krate).expect("the crate README has a Rust example");
    assert_eq!(
        a, b,
        "README.md and crates/arkad/README.md differ in their Rust example"
    );
}

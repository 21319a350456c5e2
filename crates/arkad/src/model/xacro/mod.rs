//! Xacro, natively: ROS's XML macro language expanded to URDF text, then read by the URDF
//! reader ([`super::urdf`]).
//!
//! The semantics are those of ROS's `xacro` 2.1.1 (the PyPI package, `xacro/__init__.py`),
//! which the tests use as their oracle (`tools/xacro/expand.py` and the expansions committed
//! under `tests/data/robots/xacro/`):
//!
//! - **Prefix.** An element is a xacro construct when its name has the prefix `xacro:`,
//!   whatever namespace URI the file binds to it (ROS files use `http://ros.org/wiki/xacro`,
//!   `http://wiki.ros.org/xacro` and `http://www.ros.org/wiki/xacro`): xacro itself matches
//!   the literal prefix. Attributes with that prefix are dropped from the output.
//! - **One pass, in document order.** Macros must be defined before they are called;
//!   properties are evaluated lazily, at their first use, in the table that defines them.
//! - **Properties**: `<xacro:property name value>`, `default` (only if not yet defined),
//!   `remove`, `lazy_eval="false"`, `scope="parent"|"global"`, and block properties (content
//!   instead of `value`, inserted with `xacro:insert_block`).
//! - **Macros**: `<xacro:macro name params>` with parameters `p`, defaults `p:=v`, `p:=^`
//!   and `p:=^|v` (taken from the caller's scope), `*block` (the caller's next child
//!   element) and `**block` (its content); a call `<xacro:NAME …>` evaluates its body in a
//!   new scope under the caller's (dynamic scoping, as xacro); `<xacro:call macro>`.
//! - **Expressions** `${…}`: Python's arithmetic, comparisons, `and`/`or`/`not`,
//!   conditional expressions, string concatenation, `pi` and the `math` functions, the
//!   builtins `min max round int float str bool len` (and `python.abs`) (the evaluator is in `eval.rs`). A
//!   text that is one `${…}` keeps its type; floats print as Python's `repr`. `$${` escapes.
//! - **Conditionals** `xacro:if` / `xacro:unless` (`true`, `false`, `1`, `0`, or any
//!   expression's truth value), `xacro:element xacro:name`, `xacro:attribute name value`.
//! - **Arguments**: `<xacro:arg name default>` and `$(arg NAME)`; the caller's
//!   [`XacroOptions::args`] win over the defaults.
//! - **Includes**: `<xacro:include filename [ns] [optional]>`, relative to the including
//!   file; `$(find PKG)` asks [`XacroOptions::find_package`]; `$(dirname)`. With `ns`, the
//!   included macros and properties are reached as `ns.name`.
//!
//! Not supported, each an [`Error::Parse`] at the file and line naming the construct, never
//! a silently different robot: `$(env)`, `$(optenv)`, `$(eval)`, `$(anon)`, `$(cwd)`,
//! `xacro.load_yaml` and the other `xacro.*` functions, Python constructs beyond the subset
//! above (lambdas, comprehensions, dictionaries, tuples, bitwise operators), glob patterns in
//! include file names, and integers beyond 64 bits. Comments are dropped
//! (`xacro:eval-comments` has no effect).
//!
//! **Bounds.** A hostile file cannot hang or exhaust memory: the nesting of elements, macro
//! calls, includes and property evaluations ([`XacroOptions::max_depth`]), the nodes and
//! bytes of the output ([`XacroOptions::max_nodes`], [`XacroOptions::max_output_bytes`]) and
//! the evaluation steps ([`XacroOptions::max_steps`]) are capped, and an include cycle is an
//! error. The expansion runs on a thread of its own with a large stack, so that the deepest
//! nesting the caps allow never overflows the caller's.
//!
//! # Layout
//!
//! `lexer.rs` (text into `${…}`/`$(…)` chunks, expressions into tokens), `parser.rs`
//! (expression trees), `eval.rs` (values and Python's operators and functions), `tree.rs`
//! (the XML read and written), `expand.rs` (properties, macros, blocks, conditionals,
//! includes).

mod eval;
mod expand;
mod lexer;
mod parser;
mod tree;

use std::path::{Path, PathBuf};
use std::rc::Rc;

use super::Model;
use crate::error::{Error, Result};

/// The `$(find PKG)` lookup: the directory of package `PKG`, or `None` when it is unknown.
pub type FindPackage<'a> = &'a (dyn Fn(&str) -> Option<PathBuf> + Sync);

/// Nesting allowed by default: elements, macro calls, includes and property evaluations
/// inside each other. Real descriptions nest a few tens of levels.
pub const DEFAULT_MAX_DEPTH: usize = 256;

/// Output nodes (elements and texts) allowed by default: some hundred times a large robot.
pub const DEFAULT_MAX_NODES: usize = 2_000_000;

/// Output bytes allowed by default (64 MiB).
pub const DEFAULT_MAX_OUTPUT_BYTES: usize = 64 << 20;

/// Evaluation steps (expression nodes) allowed by default: seconds of work at most.
pub const DEFAULT_MAX_STEPS: u64 = 20_000_000;

/// Stack of the expansion thread (256 MiB of address space, touched only as deep as used).
const EXPANSION_STACK_BYTES: usize = 256 << 20;

/// How a xacro file is expanded: its substitution arguments, the package lookup, the caps.
#[derive(Clone)]
#[non_exhaustive]
pub struct XacroOptions<'a> {
    /// `NAME=VALUE` pairs for `$(arg NAME)`, winning over `<xacro:arg>` defaults.
    pub args: Vec<(String, String)>,
    /// The lookup of `$(find PKG)`; without one, `$(find …)` is an error.
    pub find_package: Option<FindPackage<'a>>,
    /// The directory relative includes of text without a file are read from.
    pub base_dir: Option<PathBuf>,
    /// Whether `xacro:include` may read files (off for untrusted text, such as fuzzing).
    pub allow_files: bool,
    /// See [`DEFAULT_MAX_DEPTH`].
    pub max_depth: usize,
    /// See [`DEFAULT_MAX_NODES`].
    pub max_nodes: usize,
    /// See [`DEFAULT_MAX_OUTPUT_BYTES`].
    pub max_output_bytes: usize,
    /// See [`DEFAULT_MAX_STEPS`].
    pub max_steps: u64,
}

impl Default for XacroOptions<'_> {
    fn default() -> Self {
        Self {
            args: Vec::new(),
            find_package: None,
            base_dir: None,
            allow_files: true,
            max_depth: DEFAULT_MAX_DEPTH,
            max_nodes: DEFAULT_MAX_NODES,
            max_output_bytes: DEFAULT_MAX_OUTPUT_BYTES,
            max_steps: DEFAULT_MAX_STEPS,
        }
    }
}

impl std::fmt::Debug for XacroOptions<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("XacroOptions")
            .field("args", &self.args)
            .field("find_package", &self.find_package.map(|_| "<fn>"))
            .field("base_dir", &self.base_dir)
            .field("allow_files", &self.allow_files)
            .field("max_depth", &self.max_depth)
            .field("max_nodes", &self.max_nodes)
            .field("max_output_bytes", &self.max_output_bytes)
            .field("max_steps", &self.max_steps)
            .finish()
    }
}

impl<'a> XacroOptions<'a> {
    /// The defaults: no arguments, no package lookup, includes allowed, default caps.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds the substitution argument `name` = `value`.
    pub fn with_arg(mut self, name: impl Into<String>, value: impl Into<String>) -> Self {
        self.args.push((name.into(), value.into()));
        self
    }

    /// Sets the `$(find PKG)` lookup.
    pub fn with_find_package(mut self, find: FindPackage<'a>) -> Self {
        self.find_package = Some(find);
        self
    }

    /// Sets the directory of relative includes for text without a file.
    pub fn with_base_dir(mut self, dir: impl Into<PathBuf>) -> Self {
        self.base_dir = Some(dir.into());
        self
    }

    /// Allows or forbids includes.
    pub fn with_files(mut self, allow: bool) -> Self {
        self.allow_files = allow;
        self
    }
}

impl Model {
    /// Expands a xacro file and reads the URDF it gives; see [`from_xacro_file`].
    pub fn from_xacro(path: impl AsRef<Path>, options: &XacroOptions) -> Result<Model> {
        from_xacro_file(path.as_ref(), options)
    }
}

/// Expands the xacro file `path` into URDF text (see the [module documentation](self)).
pub fn expand_xacro_file(path: &Path, options: &XacroOptions) -> Result<String> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    run(&text, &path.display().to_string(), Some(path), options)
}

/// Expands xacro `text`, named `source_name` in errors; relative includes are read from
/// [`XacroOptions::base_dir`].
pub fn expand_xacro_str(text: &str, source_name: &str, options: &XacroOptions) -> Result<String> {
    run(text, source_name, None, options)
}

/// Expands the xacro file `path` and reads the result as URDF; errors of the URDF reader
/// name `PATH (expanded)` and the line of the expansion.
pub fn from_xacro_file(path: &Path, options: &XacroOptions) -> Result<Model> {
    let urdf = expand_xacro_file(path, options)?;
    super::urdf::from_urdf_str(&urdf, &format!("{} (expanded)", path.display()))
}

/// Expands xacro `text` and reads the result as URDF.
pub fn from_xacro_str(text: &str, source_name: &str, options: &XacroOptions) -> Result<Model> {
    let urdf = expand_xacro_str(text, source_name, options)?;
    super::urdf::from_urdf_str(&urdf, &format!("{source_name} (expanded)"))
}

/// Whether XML `text` uses xacro (declares the `xacro` prefix or has a `<xacro:` element):
/// how a description read from standard input is told from plain URDF.
pub fn looks_like_xacro(text: &str) -> bool {
    text.contains("xmlns:xacro") || text.contains("<xacro:")
}

fn run(text: &str, source: &str, path: Option<&Path>, options: &XacroOptions) -> Result<String> {
    std::thread::scope(|s| {
        let worker = std::thread::Builder::new()
            .name("xacro".to_string())
            .stack_size(EXPANSION_STACK_BYTES)
            .spawn_scoped(s, || expand(text, source, path, options));
        match worker {
            Ok(handle) => handle.join().unwrap_or_else(|_| {
                Err(Error::Model(format!(
                    "{source}: the xacro expansion failed unexpectedly"
                )))
            }),
            // No thread to be had: expand on this one, within the same caps.
            Err(_) => expand(text, source, path, options),
        }
    })
}

fn expand(text: &str, source: &str, path: Option<&Path>, options: &XacroOptions) -> Result<String> {
    let source: Rc<str> = Rc::from(source);
    let parsed = tree::parse(text, &source)?;
    let mut x = expand::Expander::new(options, path.map(Path::to_path_buf));
    x.namespaces = parsed.namespaces;
    let root = x.root(&parsed.root)?;
    Ok(tree::write(&root, &x.namespaces))
}

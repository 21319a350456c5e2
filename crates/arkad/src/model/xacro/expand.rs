//! Macro expansion: one in-order pass over the document, as xacro 2.1.1's `eval_all`, with
//! its symbol tables (properties, lazily evaluated in the table that defines them; macros,
//! scoped by the caller; namespaces of includes), and the caps that bound a hostile file.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;

use super::eval::{self, Resolver, Value};
use super::lexer::{self, Chunk};
use super::parser;
use super::tree::{self, Element, Loc, Node};
use super::XacroOptions;
use crate::error::{Error, Result};

/// A property: its text until first used, then its value.
enum Entry {
    Lazy(String),
    Value(Value),
}

/// A symbol table; `namespace` marks the tables of `<xacro:include ns>`.
struct SymTable {
    parent: Option<usize>,
    entries: HashMap<String, Entry>,
    namespace: bool,
}

/// A macro table and the macro namespaces defined in it.
struct MacroTable {
    parent: Option<usize>,
    macros: HashMap<String, Rc<Macro>>,
    namespaces: HashMap<String, usize>,
}

/// A `<xacro:macro>`: its parameters in order (block parameters keep their `*`/`**`), their
/// defaults (`(forward from the caller, default text)`), and its unevaluated body.
struct Macro {
    params: Vec<String>,
    defaults: HashMap<String, (bool, Option<String>)>,
    body: Rc<Element>,
}

/// The state of one expansion.
pub(super) struct Expander<'o, 'a> {
    options: &'o XacroOptions<'a>,
    symbols: Vec<SymTable>,
    macros: Vec<MacroTable>,
    /// Substitution arguments: the caller's, then `xacro:arg` defaults.
    args: HashMap<String, String>,
    /// The files being expanded, innermost last (relative includes and `$(dirname)`).
    files: Vec<PathBuf>,
    /// Namespace declarations of every file read, kept on the output's root.
    pub(super) namespaces: Vec<(String, String)>,
    /// Properties being evaluated, to report a circular definition.
    resolving: Vec<(usize, String)>,
    depth: usize,
    nodes: usize,
    bytes: usize,
    steps: u64,
}

/// The message for a construct at `loc`.
fn at(loc: &Loc, construct: &str, message: impl std::fmt::Display) -> Error {
    loc.err(format!("{construct}: {message}"))
}

impl<'o, 'a> Expander<'o, 'a> {
    pub(super) fn new(options: &'o XacroOptions<'a>, file: Option<PathBuf>) -> Self {
        Self {
            options,
            symbols: vec![SymTable {
                parent: None,
                entries: HashMap::new(),
                namespace: false,
            }],
            macros: vec![MacroTable {
                parent: None,
                macros: HashMap::new(),
                namespaces: HashMap::new(),
            }],
            args: options.args.iter().cloned().collect(),
            files: file.into_iter().collect(),
            namespaces: Vec::new(),
            resolving: Vec::new(),
            depth: 0,
            nodes: 0,
            bytes: 0,
            steps: 0,
        }
    }

    /// Expands a document's root element.
    pub(super) fn root(&mut self, root: &Element) -> Result<Element> {
        if root.name.starts_with("xacro:") {
            return Err(at(
                &root.loc,
                &root.name,
                "the root element cannot be a xacro construct",
            ));
        }
        let mut unused = Vec::new();
        self.element(root, 0, 0, &mut unused)
    }

    fn enter(&mut self, loc: &Loc, what: &str) -> Result<()> {
        self.depth += 1;
        if self.depth > self.options.max_depth {
            return Err(at(
                loc,
                what,
                format!(
                    "nesting deeper than {} levels (a recursive macro or include?)",
                    self.options.max_depth
                ),
            ));
        }
        Ok(())
    }

    /// Counts output against the caps.
    fn spend(&mut self, loc: &Loc, nodes: usize, bytes: usize) -> Result<()> {
        self.nodes += nodes;
        self.bytes += bytes;
        if self.nodes > self.options.max_nodes || self.bytes > self.options.max_output_bytes {
            return Err(loc.err(format!(
                "the expansion exceeds its cap of {} nodes or {} bytes",
                self.options.max_nodes, self.options.max_output_bytes
            )));
        }
        Ok(())
    }

    /// A plain element: attributes evaluated (those with the `xacro:` prefix dropped),
    /// children expanded.
    fn element(
        &mut self,
        e: &Element,
        sym: usize,
        mac: usize,
        _parent_attrs: &mut Vec<(String, String)>,
    ) -> Result<Element> {
        self.enter(&e.loc, &e.name)?;
        let mut attrs = Vec::with_capacity(e.attrs.len());
        for (n, v) in &e.attrs {
            if n.starts_with("xacro:") {
                continue;
            }
            let value = self
                .text(v, sym)
                .map_err(|m| at(&e.loc, &format!("<{}> attribute '{n}'", e.name), m))?
                .to_text();
            self.spend(&e.loc, 0, n.len() + value.len())?;
            attrs.push((n.clone(), value));
        }
        let mut children = Vec::new();
        self.children(&e.children, sym, mac, &mut children, &mut attrs)?;
        self.spend(&e.loc, 1, e.name.len())?;
        self.depth -= 1;
        Ok(Element {
            name: e.name.clone(),
            attrs,
            children,
            loc: e.loc.clone(),
        })
    }

    /// Expands `nodes` into `out`; `xacro:attribute` sets attributes in `attrs` (the element
    /// being built).
    fn children(
        &mut self,
        nodes: &[Node],
        sym: usize,
        mac: usize,
        out: &mut Vec<Node>,
        attrs: &mut Vec<(String, String)>,
    ) -> Result<()> {
        for n in nodes {
            match n {
                Node::Text(t) => {
                    let v = match self.text(t, sym) {
                        Ok(v) => v.to_text(),
                        Err(m) => return Err(self.text_error(nodes, m)),
                    };
                    self.bytes += v.len();
                    out.push(Node::Text(v));
                }
                Node::Element(e) => self.node(e, sym, mac, out, attrs)?,
            }
        }
        Ok(())
    }

    /// The error of a text node, at the line of the nearest element.
    fn text_error(&self, siblings: &[Node], message: String) -> Error {
        let loc = siblings.iter().find_map(|n| match n {
            Node::Element(e) => Some(e.loc.clone()),
            Node::Text(_) => None,
        });
        match loc {
            Some(l) => at(&l, "text", message),
            None => Error::Parse {
                source_name: self.source_name(),
                line: None,
                message: format!("text: {message}"),
            },
        }
    }

    fn source_name(&self) -> String {
        self.files
            .last()
            .map_or_else(|| "<xacro>".to_string(), |f| f.display().to_string())
    }

    /// One element of a body: a xacro construct or a plain element.
    fn node(
        &mut self,
        e: &Element,
        sym: usize,
        mac: usize,
        out: &mut Vec<Node>,
        attrs: &mut Vec<(String, String)>,
    ) -> Result<()> {
        let Some(construct) = e.name.strip_prefix("xacro:") else {
            let el = self.element(e, sym, mac, attrs)?;
            out.push(Node::Element(el));
            return Ok(());
        };
        match construct {
            "property" => self.property(e, sym),
            "macro" => self.define_macro(e, mac),
            "arg" => {
                let name = required(e, "name")?;
                let default = required(e, "default")?;
                if !self.args.contains_key(name) {
                    let v = self
                        .text(default, sym)
                        .map_err(|m| at(&e.loc, "xacro:arg", m))?;
                    self.args.insert(name.to_string(), v.to_text());
                }
                Ok(())
            }
            "if" | "unless" => {
                let cond = required(e, "value")?;
                let v = self.text(cond, sym).map_err(|m| at(&e.loc, &e.name, m))?;
                let keep = boolean(&v).ok_or_else(|| {
                    at(
                        &e.loc,
                        &e.name,
                        format!(
                            "condition \"{cond}\" evaluated to \"{}\", which is not a boolean expression",
                            v.to_text()
                        ),
                    )
                })?;
                if keep == (construct == "if") {
                    self.enter(&e.loc, &e.name)?;
                    // An xacro:attribute directly inside lands on the xacro:if element,
                    // which xacro then drops: the same here.
                    let mut dropped = Vec::new();
                    self.children(&e.children, sym, mac, out, &mut dropped)?;
                    self.depth -= 1;
                }
                Ok(())
            }
            "element" => {
                let name = required(e, "xacro:name")?;
                let name = self
                    .text(name, sym)
                    .map_err(|m| at(&e.loc, "xacro:element", m))?
                    .to_text();
                // `xacro:NAME` is a macro call under a computed name, as in xacro.
                if !name.starts_with("xacro:") || name.len() == 6 {
                    self.check_name(&e.loc, "xacro:element", &name)?;
                }
                let renamed = Element {
                    name,
                    attrs: e
                        .attrs
                        .iter()
                        .filter(|(n, _)| n != "xacro:name")
                        .cloned()
                        .collect(),
                    children: e.children.clone(),
                    loc: e.loc.clone(),
                };
                self.enter(&e.loc, "xacro:element")?;
                let r = self.node(&renamed, sym, mac, out, attrs);
                self.depth -= 1;
                r
            }
            "attribute" => {
                let name = required(e, "name")?;
                let value = required(e, "value")?;
                let name = self
                    .text(name, sym)
                    .map_err(|m| at(&e.loc, "xacro:attribute", m))?
                    .to_text();
                let value = self
                    .text(value, sym)
                    .map_err(|m| at(&e.loc, "xacro:attribute", m))?
                    .to_text();
                self.check_name(&e.loc, "xacro:attribute", &name)?;
                self.spend(&e.loc, 0, name.len() + value.len())?;
                match attrs.iter_mut().find(|(n, _)| *n == name) {
                    Some(slot) => slot.1 = value,
                    None => attrs.push((name, value)),
                }
                Ok(())
            }
            "insert_block" => self.insert_block(e, sym, mac, out, attrs),
            "include" => self.include(e, sym, mac, out),
            "call" => {
                let name = required(e, "macro")?;
                let name = self
                    .text(name, sym)
                    .map_err(|m| at(&e.loc, "xacro:call", m))?
                    .to_text();
                let mut call = e.clone();
                call.attrs.retain(|(n, _)| n != "macro");
                call.name = format!("xacro:{name}");
                self.call(&call, &name, sym, mac, out)
            }
            _ => self.call(e, construct, sym, mac, out),
        }
    }

    /// `<xacro:property>`: a value (lazily evaluated unless `lazy_eval="false"` or a
    /// `scope`), a `default`, a block property (content instead of `value`), or `remove`.
    fn property(&mut self, e: &Element, sym: usize) -> Result<()> {
        let construct = "xacro:property";
        let name = required(e, "name")?;
        let name = self
            .text(name, sym)
            .map_err(|m| at(&e.loc, construct, m))?
            .to_text();
        if !is_identifier(&name) {
            return Err(at(
                &e.loc,
                construct,
                format!("property names must be valid Python identifiers: '{name}'"),
            ));
        }
        if name.starts_with("__") {
            return Err(at(
                &e.loc,
                construct,
                format!("property names must not start with a double underscore: '{name}'"),
            ));
        }
        let flag = |this: &mut Self, attr: &str, default: &str| -> Result<bool> {
            let text = e.attr(attr).unwrap_or(default);
            let v = this.text(text, sym).map_err(|m| at(&e.loc, construct, m))?;
            boolean(&v).ok_or_else(|| {
                at(
                    &e.loc,
                    construct,
                    format!("{attr}=\"{text}\" is not a boolean"),
                )
            })
        };
        let remove = flag(self, "remove", "false")?;
        let mut value = e.attr("value").map(str::to_string);
        let default = e.attr("default");
        if [value.is_some(), default.is_some(), remove]
            .iter()
            .filter(|b| **b)
            .count()
            > 1
        {
            return Err(at(
                &e.loc,
                construct,
                format!(
                    "the attributes default, value and remove are mutually exclusive: '{name}'"
                ),
            ));
        }
        if remove {
            let mut t = Some(sym);
            while let Some(k) = t {
                self.symbols[k].entries.remove(&name);
                t = self.symbols[k].parent;
            }
            return Ok(());
        }
        if let Some(d) = default {
            if self.lookup(sym, &name).is_some() {
                return Ok(());
            }
            value = Some(d.to_string());
        }
        let mut lazy = flag(self, "lazy_eval", "true")?;
        let mut target = sym;
        match e.attr("scope") {
            Some("global") => {
                target = 0;
                lazy = false;
            }
            Some("parent") => {
                let Some(mut p) = self.symbols[sym].parent else {
                    return Ok(()); // xacro warns: no parent scope at global scope.
                };
                if !self.symbols[sym].namespace {
                    while self.symbols[p].namespace {
                        match self.symbols[p].parent {
                            Some(q) => p = q,
                            None => break,
                        }
                    }
                }
                target = p;
                lazy = false;
            }
            _ => {}
        }
        let (key, entry) = match value {
            None => (
                format!("**{name}"),
                Entry::Value(Value::Block(Rc::new(e.clone()))),
            ),
            Some(text) => {
                let v = if lazy {
                    Value::Str(Rc::from(text.as_str()))
                } else {
                    self.text(&text, sym)
                        .map_err(|m| at(&e.loc, construct, m))?
                };
                (name, literal_entry(v, lazy))
            }
        };
        self.symbols[target].entries.insert(key, entry);
        Ok(())
    }

    /// `<xacro:macro name params>`: stored unevaluated, in the current macro table.
    fn define_macro(&mut self, e: &Element, mac: usize) -> Result<()> {
        let construct = "xacro:macro";
        let mut name = required(e, "name")?;
        if name == "call" {
            return Err(at(
                &e.loc,
                construct,
                "invalid use of the macro name 'call'",
            ));
        }
        if name.contains('.') {
            return Err(at(
                &e.loc,
                construct,
                format!("macro names must not contain '.' (reserved for namespaces): '{name}'"),
            ));
        }
        if let Some(n) = name.strip_prefix("xacro:") {
            name = n;
        }
        let (params, defaults) = parse_params(e.attr("params").unwrap_or(""))
            .map_err(|m| at(&e.loc, construct, format!("macro '{name}': {m}")))?;
        self.macros[mac].macros.insert(
            name.to_string(),
            Rc::new(Macro {
                params,
                defaults,
                body: Rc::new(e.clone()),
            }),
        );
        Ok(())
    }

    /// Finds macro `fullname` from table `mac` (a dotted name goes through the namespaces
    /// of includes), with the symbol table its body is evaluated under.
    fn resolve_macro(
        &self,
        fullname: &str,
        mac: usize,
        sym: usize,
    ) -> Option<(Rc<Macro>, usize, usize)> {
        let find = |mut t: usize, name: &str| -> Option<Rc<Macro>> {
            loop {
                if let Some(m) = self.macros[t].macros.get(name) {
                    return Some(Rc::clone(m));
                }
                t = self.macros[t].parent?;
            }
        };
        if let Some(m) = find(mac, fullname) {
            return Some((m, mac, sym));
        }
        let mut parts: Vec<&str> = fullname.split('.').collect();
        let name = parts.pop()?;
        if parts.is_empty() {
            return None;
        }
        let (mut m, mut s) = (mac, sym);
        for ns in parts {
            m = loop {
                if let Some(&k) = self.macros[m].namespaces.get(ns) {
                    break k;
                }
                m = self.macros[m].parent?;
            };
            s = match self.lookup(s, ns) {
                Some(t) => match &self.symbols[t].entries[ns] {
                    Entry::Value(Value::Namespace(k)) => *k,
                    _ => return None,
                },
                None => return None,
            };
        }
        find(m, name).map(|x| (x, m, s))
    }

    /// A macro call `<xacro:NAME attrs>blocks</xacro:NAME>` (xacro's `handle_macro_call`).
    fn call(
        &mut self,
        e: &Element,
        name: &str,
        sym: usize,
        mac: usize,
        out: &mut Vec<Node>,
    ) -> Result<()> {
        let tag = format!("xacro:{name}");
        let (m, m_mac, m_sym) = self.resolve_macro(name, mac, sym).ok_or_else(|| {
            at(
                &e.loc,
                &tag,
                format!("unknown macro name or unsupported xacro construct: {tag}"),
            )
        })?;
        self.enter(&e.loc, &tag)?;
        let scope = self.symbols.len();
        self.symbols.push(SymTable {
            parent: Some(m_sym),
            entries: HashMap::new(),
            namespace: false,
        });
        let scoped_macros = self.macros.len();
        self.macros.push(MacroTable {
            parent: Some(m_mac),
            macros: HashMap::new(),
            namespaces: HashMap::new(),
        });
        let mut params = m.params.clone();
        for (n, v) in &e.attrs {
            let Some(k) = params.iter().position(|p| p == n) else {
                return Err(at(&e.loc, &tag, format!("invalid parameter \"{n}\"")));
            };
            params.remove(k);
            let v = self
                .text(v, sym)
                .map_err(|msg| at(&e.loc, &tag, format!("parameter '{n}': {msg}")))?;
            self.symbols[scope]
                .entries
                .insert(n.clone(), literal_entry(v, false));
        }
        // The blocks, evaluated in the caller's scope, are the call's element children.
        let mut content = Vec::new();
        let mut dropped = Vec::new();
        self.children(&e.children, sym, mac, &mut content, &mut dropped)?;
        let mut blocks = content.into_iter().filter_map(|n| match n {
            Node::Element(b) => Some(b),
            Node::Text(_) => None,
        });
        for p in params.clone().iter().filter(|p| p.starts_with('*')) {
            let b = blocks.next().ok_or_else(|| {
                at(
                    &e.loc,
                    &tag,
                    format!("not enough blocks for parameter '{p}'"),
                )
            })?;
            params.retain(|q| q != p);
            self.symbols[scope]
                .entries
                .insert(p.clone(), Entry::Value(Value::Block(Rc::new(b))));
        }
        if let Some(b) = blocks.next() {
            return Err(at(&b.loc, &tag, format!("unused block \"{}\"", b.name)));
        }
        let mut missing = Vec::new();
        for p in params {
            match m.defaults.get(&p) {
                Some((forward, default)) => {
                    let forwarded = if *forward { self.lookup(sym, &p) } else { None };
                    let v = match (forwarded, default) {
                        (Some(t), _) => self.resolve(t, &p).map_err(|msg| at(&e.loc, &tag, msg))?,
                        (None, Some(d)) => self
                            .text(d, sym)
                            .map_err(|msg| at(&e.loc, &tag, format!("default of '{p}': {msg}")))?,
                        (None, None) => {
                            return Err(at(
                                &e.loc,
                                &tag,
                                format!("undefined property to forward: {p}"),
                            ))
                        }
                    };
                    self.symbols[scope]
                        .entries
                        .insert(p, literal_entry(v, false));
                }
                None => missing.push(p),
            }
        }
        if !missing.is_empty() {
            return Err(at(
                &e.loc,
                &tag,
                format!("undefined parameters [{}]", missing.join(",")),
            ));
        }
        let mut dropped = Vec::new();
        self.children(&m.body.children, scope, scoped_macros, out, &mut dropped)?;
        self.depth -= 1;
        Ok(())
    }

    /// `<xacro:insert_block name>`: a `**` block (or block property) inserts its content, a
    /// `*` block the element itself; evaluated again in the current scope, as xacro does.
    fn insert_block(
        &mut self,
        e: &Element,
        sym: usize,
        mac: usize,
        out: &mut Vec<Node>,
        attrs: &mut Vec<(String, String)>,
    ) -> Result<()> {
        let construct = "xacro:insert_block";
        let name = required(e, "name")?;
        let (block, content_only) = [(format!("**{name}"), true), (format!("*{name}"), false)]
            .into_iter()
            .find_map(|(key, content)| {
                self.lookup(sym, &key)
                    .and_then(|t| match &self.symbols[t].entries[&key] {
                        Entry::Value(Value::Block(b)) => Some((Rc::clone(b), content)),
                        _ => None,
                    })
            })
            .ok_or_else(|| at(&e.loc, construct, format!("undefined block \"{name}\"")))?;
        let (nodes, bytes) = block.size();
        self.spend(&e.loc, nodes, bytes)?;
        self.enter(&e.loc, construct)?;
        if content_only {
            let mut dropped = Vec::new();
            self.children(&block.children, sym, mac, out, &mut dropped)?;
        } else {
            self.node(&block, sym, mac, out, attrs)?;
        }
        self.depth -= 1;
        Ok(())
    }

    /// `<xacro:include filename [ns] [optional]>`: the included file's root content, expanded
    /// in the current tables or in a new namespace.
    fn include(&mut self, e: &Element, sym: usize, mac: usize, out: &mut Vec<Node>) -> Result<()> {
        let construct = "xacro:include";
        let spec = required(e, "filename")?;
        let spec = self
            .text(spec, sym)
            .map_err(|m| at(&e.loc, construct, m))?
            .to_text();
        if spec.contains(['*', '?', '[']) {
            return Err(at(
                &e.loc,
                construct,
                format!("glob patterns in filenames are not supported: '{spec}'"),
            ));
        }
        let optional = match e.attr("optional") {
            Some(t) => boolean(&Value::Str(Rc::from(t))).ok_or_else(|| {
                at(
                    &e.loc,
                    construct,
                    format!("optional=\"{t}\" is not a boolean"),
                )
            })?,
            None => false,
        };
        if !self.options.allow_files {
            return Err(at(
                &e.loc,
                construct,
                format!("'{spec}': includes are disabled"),
            ));
        }
        let mut path = PathBuf::from(&spec);
        if path.is_relative() {
            if let Some(dir) = self.current_dir() {
                path = dir.join(path);
            }
        }
        if self.files.iter().any(|f| f == &path) {
            return Err(at(
                &e.loc,
                construct,
                format!("'{}' includes itself (an include cycle)", path.display()),
            ));
        }
        let text = match std::fs::read_to_string(&path) {
            Ok(t) => t,
            Err(_) if optional => return Ok(()),
            Err(err) => {
                return Err(at(
                    &e.loc,
                    construct,
                    format!("cannot read '{}': {err}", path.display()),
                ))
            }
        };
        self.spend(&e.loc, 0, text.len())?;
        let source: Rc<str> = Rc::from(path.display().to_string().as_str());
        let parsed = tree::parse(&text, &source)?;
        for ns in parsed.namespaces {
            if !self.namespaces.iter().any(|(p, _)| *p == ns.0) {
                self.namespaces.push(ns);
            }
        }
        let (isym, imac) = match e.attr("ns") {
            Some(ns) => {
                let ns = self
                    .text(ns, sym)
                    .map_err(|m| at(&e.loc, construct, m))?
                    .to_text();
                let m = self.macros.len();
                self.macros.push(MacroTable {
                    parent: None,
                    macros: HashMap::new(),
                    namespaces: HashMap::new(),
                });
                self.macros[mac].namespaces.insert(ns.clone(), m);
                let s = self.symbols.len();
                self.symbols.push(SymTable {
                    parent: Some(sym),
                    entries: HashMap::new(),
                    namespace: true,
                });
                self.symbols[sym]
                    .entries
                    .insert(ns, Entry::Value(Value::Namespace(s)));
                (s, m)
            }
            None => (sym, mac),
        };
        self.enter(&e.loc, construct)?;
        self.files.push(path);
        let mut dropped = Vec::new();
        self.children(&parsed.root.children, isym, imac, out, &mut dropped)?;
        self.files.pop();
        self.depth -= 1;
        Ok(())
    }

    /// A computed element or attribute name must be an XML name whose prefix, if any, is
    /// declared (and not a namespace declaration), so that the output stays well-formed XML.
    fn check_name(&self, loc: &Loc, construct: &str, name: &str) -> Result<()> {
        let valid = name
            .chars()
            .next()
            .is_some_and(|c| c.is_alphabetic() || c == '_')
            && name
                .chars()
                .all(|c| c.is_alphanumeric() || matches!(c, '_' | '-' | '.' | ':'));
        let prefix_ok = match name.split_once(':') {
            None => true,
            Some((p, local)) => {
                !local.is_empty()
                    && !local.contains(':')
                    && self.namespaces.iter().any(|(q, _)| q == p)
            }
        };
        if !valid || !prefix_ok || name.starts_with("xmlns") || name.starts_with("xacro:") {
            return Err(at(
                loc,
                construct,
                format!("'{name}' is not a usable XML name"),
            ));
        }
        Ok(())
    }

    fn current_dir(&self) -> Option<PathBuf> {
        match self.files.last() {
            Some(f) => f.parent().map(Path::to_path_buf),
            None => self.options.base_dir.clone(),
        }
    }

    /// The table defining `name`, from `sym` up.
    fn lookup(&self, sym: usize, name: &str) -> Option<usize> {
        let mut t = sym;
        loop {
            if self.symbols[t].entries.contains_key(name) {
                return Some(t);
            }
            t = self.symbols[t].parent?;
        }
    }

    /// The value of property `name` of table `t`, evaluating it (in `t`) on first use.
    fn resolve(&mut self, t: usize, name: &str) -> std::result::Result<Value, String> {
        let text = match self.symbols[t].entries.get(name) {
            Some(Entry::Value(v)) => return Ok(v.clone()),
            Some(Entry::Lazy(text)) => text.clone(),
            None => return Err(format!("name '{name}' is not defined")),
        };
        if self.resolving.iter().any(|(k, n)| *k == t && n == name) {
            let chain: Vec<&str> = self.resolving.iter().map(|(_, n)| n.as_str()).collect();
            return Err(format!(
                "circular variable definition: {} -> {name}",
                chain.join(" -> ")
            ));
        }
        if self.resolving.len() >= self.options.max_depth {
            return Err(format!(
                "properties nested deeper than {} levels",
                self.options.max_depth
            ));
        }
        self.resolving.push((t, name.to_string()));
        let v = self.text(&text, t);
        self.resolving.pop();
        let v = literal(v?);
        self.symbols[t]
            .entries
            .insert(name.to_string(), Entry::Value(v.clone()));
        Ok(v)
    }

    /// xacro's `eval_text`: a lone `${…}` or `$(…)` keeps its type, anything else is the
    /// concatenation of the parts' texts.
    fn text(&mut self, text: &str, sym: usize) -> std::result::Result<Value, String> {
        let chunks = lexer::chunks(text)?;
        let mut parts = Vec::with_capacity(chunks.len());
        for c in chunks {
            parts.push(match c {
                Chunk::Text(t) => Value::Str(Rc::from(t)),
                Chunk::Expr(s) => {
                    let inner = self.text(s, sym)?.to_text();
                    self.expression(&inner, sym).map_err(|m| {
                        format!("{m} (when evaluating expression '{}')", lexer::clip(s))
                    })?
                }
                Chunk::Extension(s) => {
                    let inner = self.text(s, sym)?.to_text();
                    Value::Str(Rc::from(self.extension(&inner)?.as_str()))
                }
            });
        }
        if parts.len() == 1 {
            return Ok(parts.pop().unwrap_or(Value::None));
        }
        let mut s = String::new();
        for p in parts {
            s.push_str(&p.to_text());
            if s.len() > eval::MAX_VALUE_BYTES {
                return Err(format!("text longer than {} bytes", eval::MAX_VALUE_BYTES));
            }
        }
        Ok(Value::Str(Rc::from(s.as_str())))
    }

    fn expression(&mut self, text: &str, sym: usize) -> std::result::Result<Value, String> {
        let e = parser::parse(text)?;
        let mut scope = Scope {
            x: self,
            table: sym,
        };
        eval::eval(&e, &mut scope)
    }

    /// A substitution argument: `find PKG`, `arg NAME`, `dirname`.
    fn extension(&mut self, text: &str) -> std::result::Result<String, String> {
        let words: Vec<&str> = text.split_whitespace().collect();
        match words.as_slice() {
            ["find", pkg] => {
                let find = self
                    .options
                    .find_package
                    .ok_or_else(|| format!("$(find {pkg}): no package lookup was given"))?;
                find(pkg)
                    .map(|p| p.display().to_string())
                    .ok_or_else(|| format!("$(find {pkg}): package '{pkg}' not found"))
            }
            ["find", ..] => Err(format!("$({text}): find takes exactly one package name")),
            ["arg", name] => self
                .args
                .get(*name)
                .cloned()
                .ok_or_else(|| format!("undefined substitution argument '{name}' in $({text}) (declare it with <xacro:arg> or give it)")),
            ["dirname"] => self
                .current_dir()
                .map(|d| std::path::absolute(&d).unwrap_or(d).display().to_string())
                .ok_or_else(|| "$(dirname): no file or directory information available".to_string()),
            [cmd, ..] => Err(format!("the substitution $({cmd} …) is not supported by arkad's xacro (supported: find, arg, dirname)")),
            [] => Err("empty substitution $()".to_string()),
        }
    }
}

/// Evaluation of names in a symbol table, for [`eval::eval`].
struct Scope<'s, 'o, 'a> {
    x: &'s mut Expander<'o, 'a>,
    table: usize,
}

impl Resolver for Scope<'_, '_, '_> {
    fn name(&mut self, name: &str) -> std::result::Result<Value, String> {
        match self.x.lookup(self.table, name) {
            Some(t) => self.x.resolve(t, name),
            None => eval::global(name).ok_or_else(|| format!("name '{name}' is not defined")),
        }
    }

    fn member(&mut self, table: usize, name: &str) -> std::result::Result<Value, String> {
        match self.x.lookup(table, name) {
            Some(t) => self.x.resolve(t, name),
            None => Err(format!("name '{name}' is not defined in the namespace")),
        }
    }

    fn tick(&mut self) -> std::result::Result<(), String> {
        self.x.steps += 1;
        if self.x.steps > self.x.options.max_steps {
            return Err(format!(
                "the expansion exceeds its cap of {} evaluation steps",
                self.x.options.max_steps
            ));
        }
        Ok(())
    }
}

/// A required attribute of a xacro construct.
fn required<'e>(e: &'e Element, name: &str) -> Result<&'e str> {
    e.attr(name)
        .ok_or_else(|| at(&e.loc, &e.name, format!("missing attribute '{name}'")))
}

/// xacro's `get_boolean_value`: `true`/`True`/`false`/`False` and integer text for strings,
/// Python truth for other values.
fn boolean(v: &Value) -> Option<bool> {
    match v {
        Value::Str(s) => match s.as_ref() {
            "true" | "True" => Some(true),
            "false" | "False" => Some(false),
            t => t.trim().parse::<i64>().ok().map(|i| i != 0),
        },
        other => Some(other.truthy()),
    }
}

/// xacro's `Table._eval_literal`: text in single quotes loses them; text without `_` that
/// reads as an integer, a float or a boolean becomes one.
fn literal(v: Value) -> Value {
    let Value::Str(s) = &v else {
        return v;
    };
    if s.len() >= 2 && s.starts_with('\'') && s.ends_with('\'') {
        return Value::Str(Rc::from(&s[1..s.len() - 1]));
    }
    if s.contains('_') {
        return v;
    }
    if let Ok(i) = s.trim().parse::<i64>() {
        return Value::Int(i);
    }
    if let Some(f) = eval::parse_python_float(s) {
        return Value::Float(f);
    }
    match boolean(&v) {
        Some(b) if !s.trim().is_empty() => Value::Bool(b),
        _ => v,
    }
}

/// A table entry as xacro's `_setitem` stores it: literals converted, text left for lazy
/// evaluation when `lazy`.
fn literal_entry(v: Value, lazy: bool) -> Entry {
    match literal(v) {
        Value::Str(s) if lazy => Entry::Lazy(s.to_string()),
        other => Entry::Value(other),
    }
}

fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    let keyword = matches!(
        name,
        "and"
            | "or"
            | "not"
            | "if"
            | "else"
            | "in"
            | "is"
            | "for"
            | "lambda"
            | "None"
            | "True"
            | "False"
            | "def"
            | "class"
            | "return"
            | "import"
            | "from"
            | "while"
            | "with"
            | "yield"
            | "pass"
            | "del"
            | "global"
            | "try"
            | "except"
            | "raise"
            | "assert"
            | "elif"
            | "break"
            | "continue"
            | "finally"
            | "as"
            | "async"
            | "await"
            | "nonlocal"
    );
    !keyword
        && chars.next().is_some_and(|c| c.is_alphabetic() || c == '_')
        && chars.all(|c| c.is_alphanumeric() || c == '_')
}

type Params = (Vec<String>, HashMap<String, (bool, Option<String>)>);

/// A macro's `params`: names, `*block` and `**block`, defaults `name:=value` or `name=value`,
/// `name:=^` (forwarded from the caller's scope) and `name:=^|value` (forwarded, else
/// value); a default is `${…}`, `$(…)`, or a run of quoted strings and other non-space
/// characters (xacro's `re_macro_arg`).
fn parse_params(text: &str) -> std::result::Result<Params, String> {
    let mut names = Vec::new();
    let mut defaults = HashMap::new();
    let mut rest = text.trim_start();
    while !rest.is_empty() {
        let end = rest
            .find(|c: char| c.is_whitespace() || c == ':' || c == '=')
            .unwrap_or(rest.len());
        let name = &rest[..end];
        if name.is_empty() {
            return Err(format!("malformed parameter list '{}'", lexer::clip(rest)));
        }
        let after = rest[end..].trim_start();
        let assign = if let Some(a) = after.strip_prefix(":=") {
            Some(a)
        } else {
            after.strip_prefix('=')
        };
        match assign {
            Some(a) => {
                if name.starts_with('*') {
                    return Err(format!("block parameter '{name}' cannot have a default"));
                }
                let mut a = a.trim_start();
                let forward = a.starts_with('^');
                if forward {
                    a = &a[1..];
                    a = a.strip_prefix('|').unwrap_or(a);
                }
                let (value, next) = default_value(a)?;
                let value = (!value.is_empty()).then(|| value.to_string());
                if !forward && value.is_none() {
                    return Err(format!("parameter '{name}' has an empty default"));
                }
                defaults.insert(name.to_string(), (forward, value));
                rest = next.trim_start();
            }
            None => rest = after,
        }
        if names.iter().any(|n| n == name) {
            return Err(format!("parameter '{name}' is listed twice"));
        }
        names.push(name.to_string());
    }
    Ok((names, defaults))
}

/// The default value at the start of `s` and what follows it.
fn default_value(s: &str) -> std::result::Result<(&str, &str), String> {
    for (open, close) in [("${", '}'), ("$(", ')')] {
        if s.starts_with(open) {
            if let Some(k) = s.find(close) {
                let rest = &s[k + 1..];
                if rest.is_empty() || rest.starts_with(char::is_whitespace) {
                    return Ok((&s[..=k], rest));
                }
            }
        }
    }
    let bytes = s.as_bytes();
    let mut i = 0;
    while i < bytes.len() && !bytes[i].is_ascii_whitespace() {
        if bytes[i] == b'\'' || bytes[i] == b'"' {
            let close = s[i + 1..]
                .find(bytes[i] as char)
                .ok_or_else(|| format!("unterminated quote in default '{}'", lexer::clip(s)))?;
            i += close + 2;
        } else {
            i += 1;
        }
    }
    Ok((&s[..i], &s[i..]))
}

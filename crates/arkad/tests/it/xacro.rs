//! Native xacro against its oracle: ROS's `xacro` 2.1.1 (PyPI), whose expansions
//! `tools/xacro/expand.py` committed under `tests/data/xacro/`. Each expansion of arkad must
//! equal the oracle's element for element, attribute for attribute (the same text: floats
//! print as Python's `repr`), and the models read from both must be the same (their URDF
//! exports identical, so every joint, frame and number agrees exactly, within 1e-12 a
//! fortiori).

use std::path::{Path, PathBuf};

use arkad::model::xacro::{self, XacroOptions};
use arkad::Model;
use arkad_testkit::paths::data_dir;

/// The package map of `tools/xacro/expand.py`.
fn find_package(name: &str) -> Option<PathBuf> {
    let folder = match name {
        "abb_irb140" => "robots/xacro/abb_irb140_description",
        "kuka_kr3_support" => "robots/xacro/kuka_description/kuka_kr3",
        "kuka_resources" => "robots/xacro/kuka_description/kuka_resources",
        "arkad_fixtures" => "xacro/arkad_fixtures",
        _ => return None,
    };
    Some(data_dir().join(folder))
}

/// (input, oracle's expansion, arguments), as in `tools/xacro/expand.py`.
type Case = (
    &'static str,
    &'static str,
    &'static [(&'static str, &'static str)],
);

const CASES: [Case; 9] = [
    (
        "robots/xacro/abb_irb140_description/urdf/irb140.xacro",
        "xacro/expanded/irb140.urdf",
        &[],
    ),
    (
        "robots/xacro/kuka_description/kuka_kr3/urdf/kr3r540.xacro",
        "xacro/expanded/kr3r540.urdf",
        &[],
    ),
    (
        "robots/xacro/unimation_puma560_description/urdf/puma560_robot.urdf.xacro",
        "xacro/expanded/puma560_robot.urdf",
        &[],
    ),
    (
        "xacro/arkad_fixtures/urdf/blocks.urdf.xacro",
        "xacro/arkad_fixtures/expanded/blocks.urdf",
        &[],
    ),
    (
        "xacro/arkad_fixtures/urdf/conditionals.urdf.xacro",
        "xacro/arkad_fixtures/expanded/conditionals.urdf",
        &[],
    ),
    (
        "xacro/arkad_fixtures/urdf/element_attribute.urdf.xacro",
        "xacro/arkad_fixtures/expanded/element_attribute.urdf",
        &[],
    ),
    (
        "xacro/arkad_fixtures/urdf/args.urdf.xacro",
        "xacro/arkad_fixtures/expanded/args.urdf",
        &[],
    ),
    (
        "xacro/arkad_fixtures/urdf/args.urdf.xacro",
        "xacro/arkad_fixtures/expanded/args_given.urdf",
        &[
            ("robot_name", "given"),
            ("prefix", "left_"),
            ("arm_length", "0.7"),
            ("with_tool", "true"),
        ],
    ),
    (
        "xacro/arkad_fixtures/urdf/namespaces.urdf.xacro",
        "xacro/arkad_fixtures/expanded/namespaces.urdf",
        &[],
    ),
];

fn options(args: &[(&str, &str)]) -> XacroOptions<'static> {
    let mut o = XacroOptions::new().with_find_package(&find_package);
    for (n, v) in args {
        o = o.with_arg(*n, *v);
    }
    o
}

/// An element in a comparable form: name, sorted attributes (minidom sorts them), children,
/// and the non-blank text trimmed.
#[derive(Debug, PartialEq)]
struct Canon {
    name: String,
    attrs: Vec<(String, String)>,
    text: Vec<String>,
    children: Vec<Canon>,
}

fn canon(node: roxmltree::Node) -> Canon {
    let mut attrs: Vec<(String, String)> = node
        .attributes()
        .map(|a| (a.name().to_string(), a.value().to_string()))
        .collect();
    attrs.sort();
    Canon {
        name: node.tag_name().name().to_string(),
        attrs,
        text: node
            .children()
            .filter(|c| c.is_text())
            .filter_map(|c| c.text())
            .map(str::trim)
            .filter(|t| !t.is_empty())
            .map(str::to_string)
            .collect(),
        children: node
            .children()
            .filter(|c| c.is_element())
            .map(canon)
            .collect(),
    }
}

fn canon_text(xml: &str) -> Canon {
    canon(roxmltree::Document::parse(xml).unwrap().root_element())
}

#[test]
fn expansions_equal_the_oracle() {
    for (input, expected, args) in CASES {
        let ours = xacro::expand_xacro_file(&data_dir().join(input), &options(args))
            .unwrap_or_else(|e| panic!("{input}: {e}"));
        let theirs = std::fs::read_to_string(data_dir().join(expected)).unwrap();
        assert_eq!(
            canon_text(&ours),
            canon_text(&theirs),
            "{input} with {args:?}"
        );
    }
}

#[test]
fn models_from_xacro_equal_models_from_the_oracle() {
    for (input, expected, args) in CASES {
        let path = data_dir().join(input);
        let ours = Model::from_xacro(&path, &options(args)).unwrap();
        let theirs = Model::from_urdf(data_dir().join(expected)).unwrap();
        assert_eq!(ours.nq(), theirs.nq(), "{input}");
        assert_eq!(ours.to_urdf(), theirs.to_urdf(), "{input}");
    }
    // The robots the README of tests/data/robots promises: 8 joints (fixed ones included)
    // for irb140 and kr3r540, 6 moving joints each.
    for (input, nq) in [(CASES[0].0, 6), (CASES[1].0, 6), (CASES[2].0, 6)] {
        let m = Model::from_xacro(data_dir().join(input), &options(&[])).unwrap();
        assert_eq!(m.nq(), nq, "{input}");
    }
}

/// Expands `text` (no files), giving the error message on failure; the output cap is
/// lowered to 20 000 nodes so that the hostile cases stop quickly.
fn expand(text: &str) -> Result<String, String> {
    let mut options = XacroOptions::new().with_files(false);
    options.max_nodes = 20_000;
    xacro::expand_xacro_str(text, "t.xacro", &options).map_err(|e| e.to_string())
}

fn robot(body: &str) -> String {
    format!("<robot name=\"r\" xmlns:xacro=\"http://wiki.ros.org/xacro\">\n{body}\n</robot>")
}

#[test]
fn expressions_follow_python() {
    let cases = [
        ("${1 + 2}", "3"),
        ("${7 / 2}", "3.5"),
        ("${-7 // 2}", "-4"),
        ("${-7 % 3}", "2"),
        ("${2 ** -1}", "0.5"),
        ("${-2 ** 2}", "-4"),
        ("${1 &lt; 2 &lt; 3}", "True"),
        ("${0 or 'x'}", "x"),
        ("${1 and 0}", "0"),
        ("${'a' + 'b' * 2}", "abb"),
        ("${round(2.5)}", "2"),
        ("${pi}", "3.141592653589793"),
        ("${math.floor(-0.5)}", "-1"),
        ("${1e16}", "1e+16"),
        ("${0.1 + 0.2}", "0.30000000000000004"),
        ("${'yes' if 3 in [1, 2, 3] else 'no'}", "yes"),
        ("a${1}b $${x}", "a1b ${x}"),
    ];
    for (expr, want) in cases {
        let out = expand(&robot(&format!("<link name=\"{expr}\"/>"))).unwrap();
        assert!(
            out.contains(&format!("<link name=\"{want}\"/>")),
            "{expr}: {out}"
        );
    }
}

#[test]
fn unsupported_constructs_are_errors_at_their_line() {
    let cases = [
        ("<link name=\"$(env HOME)\"/>", "env"),
        ("<link name=\"$(optenv X y)\"/>", "optenv"),
        ("<link name=\"${xacro.load_yaml('a.yaml')}\"/>", "load_yaml"),
        ("<link name=\"${[x for x in y]}\"/>", "for"),
        ("<link name=\"${{'a': 1}}\"/>", "expression"),
        ("<link name=\"${1 | 2}\"/>", "'|'"),
        ("<xacro:nonexistent/>", "xacro:nonexistent"),
        ("<link name=\"${undefined_name}\"/>", "undefined_name"),
        ("<link name=\"${2 ** 100}\"/>", "overflow"),
        ("<link name=\"${sqrt(-1)}\"/>", "domain"),
        ("<link name=\"${1/0}\"/>", "division by zero"),
        (
            "<xacro:if value=\"maybe\"><link name=\"a\"/></xacro:if>",
            "not a boolean",
        ),
        (
            "<xacro:include filename=\"other.xacro\"/>",
            "includes are disabled",
        ),
        ("<link name=\"$(find pkg)\"/>", "find pkg"),
        ("<link name=\"$(arg missing)\"/>", "missing"),
    ];
    for (body, needle) in cases {
        let err = expand(&robot(body)).unwrap_err();
        assert!(err.starts_with("t.xacro:2: "), "{body}: {err}");
        assert!(err.contains(needle), "{body}: {err}");
    }
}

#[test]
fn macro_errors_name_the_macro() {
    let m = "<xacro:macro name=\"m\" params=\"a *b\"><link name=\"${a}\"/></xacro:macro>";
    for (call, needle) in [
        ("<xacro:m a=\"1\"/>", "not enough blocks"),
        ("<xacro:m a=\"1\"><x/><y/></xacro:m>", "unused block"),
        ("<xacro:m><x/></xacro:m>", "undefined parameters [a]"),
        (
            "<xacro:m a=\"1\" c=\"2\"><x/></xacro:m>",
            "invalid parameter",
        ),
    ] {
        let err = expand(&robot(&format!("{m}\n{call}"))).unwrap_err();
        assert!(
            err.contains("xacro:m") && err.contains(needle),
            "{call}: {err}"
        );
    }
}

#[test]
fn hostile_files_stop_at_the_caps() {
    // Infinite recursion.
    let err = expand(&robot(
        "<xacro:macro name=\"m\"><xacro:m/></xacro:macro><xacro:m/>",
    ))
    .unwrap_err();
    assert!(err.contains("nesting deeper"), "{err}");
    // Exponential growth: 2^40 links.
    let mut body = String::from("<xacro:macro name=\"m0\"><link name=\"x\"/></xacro:macro>");
    for k in 1..=40 {
        body.push_str(&format!(
            "<xacro:macro name=\"m{k}\"><xacro:m{p}/><xacro:m{p}/></xacro:macro>",
            p = k - 1
        ));
    }
    body.push_str("<xacro:m40/>");
    let err = expand(&robot(&body)).unwrap_err();
    assert!(err.contains("cap"), "{err}");
    // A huge string.
    let err = expand(&robot("<link name=\"${'a' * 1000000000}\"/>")).unwrap_err();
    assert!(err.contains("bytes"), "{err}");
    // Circular properties.
    let err = expand(&robot(
        "<xacro:property name=\"a\" value=\"${b}\"/><xacro:property name=\"b\" value=\"${a}\"/><link name=\"${a}\"/>",
    ))
    .unwrap_err();
    assert!(err.contains("circular"), "{err}");
    // Deep parentheses.
    let deep = format!(
        "<link name=\"${{{}1{}}}\"/>",
        "(".repeat(5000),
        ")".repeat(5000)
    );
    assert!(expand(&robot(&deep)).unwrap_err().contains("nested deeper"));
}

#[test]
fn include_cycles_are_errors() {
    let dir = std::env::temp_dir().join(format!("arkad-xacro-cycle-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let a = dir.join("a.xacro");
    std::fs::write(&a, robot("<xacro:include filename=\"b.xacro\"/>")).unwrap();
    std::fs::write(
        dir.join("b.xacro"),
        robot("<xacro:include filename=\"a.xacro\"/>"),
    )
    .unwrap();
    let err = xacro::expand_xacro_file(Path::new(&a), &XacroOptions::new())
        .unwrap_err()
        .to_string();
    std::fs::remove_dir_all(&dir).ok();
    assert!(err.contains("include cycle"), "{err}");
}

#[test]
fn the_prefix_counts_whatever_its_namespace() {
    for uri in [
        "http://ros.org/wiki/xacro",
        "http://wiki.ros.org/xacro",
        "urn:anything",
    ] {
        let text = format!(
            "<robot name=\"r\" xmlns:xacro=\"{uri}\"><xacro:property name=\"n\" value=\"l\"/><link name=\"${{n}}\"/></robot>"
        );
        let out = expand(&text).unwrap();
        assert!(
            out.contains("<link name=\"l\"/>") && !out.contains("xacro"),
            "{uri}: {out}"
        );
    }
}

#[test]
fn abs_is_only_python_abs_as_in_xacro() {
    assert!(expand(&robot("<link name=\"${abs(-1)}\"/>"))
        .unwrap_err()
        .contains("abs"));
    assert!(expand(&robot("<link name=\"${python.abs(-1)}\"/>"))
        .unwrap()
        .contains("name=\"1\""));
}

//! `arkad report`: a report for every built-in robot, parsed as XML (the page is well-formed
//! XHTML), with its sections and plots, numbers equal to the library's at the printed
//! precision, the same page for the same seed outside the timing section, and one-line errors.

use std::path::{Path, PathBuf};

use crate::common::*;
use arkad::analysis::{home_configuration, point_to_point};
use arkad::dynamics::{rnea, DynamicsOptions};
use arkad::kinematics::ee_pose;
use arkad::model::robots::builtin;

/// Workspace samples per report: enough for every section to have content, few enough for the
/// whole file to run in seconds in the test profile.
const SAMPLES: &str = "2000";
/// Calls per timed loop: the timing section is exercised, not measured.
const BENCH_ITERS: &str = "20";

fn scratch(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("arkad-report-{}-{name}", std::process::id()))
}

/// Runs `arkad report ROBOT --out DIR` and returns the page.
fn report(robot: &str, dir: &Path, extra: &[&str]) -> String {
    let d = dir.to_str().unwrap();
    let mut args = vec![
        "report",
        robot,
        "--out",
        d,
        "--samples",
        SAMPLES,
        "--bench-iters",
        BENCH_ITERS,
    ];
    args.extend(extra);
    let out = arkad(&args);
    assert!(
        out.status.success(),
        "{robot}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    let page = dir.join("index.html");
    let last = stdout.lines().last().unwrap_or_default();
    assert!(
        last.starts_with("open ") && last.ends_with("index.html"),
        "{robot}: the summary ends with the path to open: {stdout}"
    );
    std::fs::read_to_string(page).expect("the report is written")
}

fn parse(text: &str) -> roxmltree::Document<'_> {
    let options = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..Default::default()
    };
    roxmltree::Document::parse_with_options(text, options).expect("well-formed XHTML")
}

fn by_id<'a, 'i>(doc: &'a roxmltree::Document<'i>, id: &str) -> Option<roxmltree::Node<'a, 'i>> {
    doc.descendants().find(|n| n.attribute("id") == Some(id))
}

/// The body rows of table `id`, as cell texts.
fn rows(doc: &roxmltree::Document, id: &str) -> Vec<Vec<String>> {
    let table = by_id(doc, id).unwrap_or_else(|| panic!("table {id}"));
    table
        .descendants()
        .filter(|n| n.has_tag_name("tr"))
        .filter(|tr| tr.children().any(|c| c.has_tag_name("td")))
        .map(|tr| {
            tr.children()
                .filter(|c| c.has_tag_name("td"))
                .map(|td| td.text().unwrap_or_default().to_string())
                .collect()
        })
        .collect()
}

fn numbers(cell: &str) -> Vec<f64> {
    cell.split(", ").map(|s| s.parse().unwrap()).collect()
}

/// `printed` is `exact` rounded to `digits` decimals.
fn printed_as(printed: f64, exact: f64, digits: i32, what: &str) {
    let half_ulp = 0.5 * 10f64.powi(-digits) * (1.0 + 1e-9);
    assert!(
        (printed - exact).abs() <= half_ulp,
        "{what}: printed {printed}, library {exact}"
    );
}

fn robots() -> Vec<(String, String)> {
    let v = json(&arkad(&["robots", "--json"]));
    v["robots"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            (
                r["name"].as_str().unwrap().to_string(),
                r["kind"].as_str().unwrap().to_string(),
            )
        })
        .collect()
}

#[test]
fn every_builtin_robot_gets_a_complete_self_contained_report() {
    let list = robots();
    assert!(list.len() >= 14, "{list:?}");
    for (name, kind) in &list {
        let dir = scratch(&format!("all-{name}"));
        let text = report(name, &dir, &[]);
        let doc = parse(&text);
        for id in ["model", "workspace", "trajectory", "closed-loop", "timing"] {
            let s = by_id(&doc, id).unwrap_or_else(|| panic!("{name}: section {id}"));
            assert!(s.has_tag_name("section"), "{name}: {id}");
        }
        // Self-contained: no script, no external resource, links only within the page.
        for n in doc.descendants().filter(|n| n.is_element()) {
            assert!(
                !n.has_tag_name("script") && !n.has_tag_name("link") && !n.has_tag_name("img"),
                "{name}: <{}>",
                n.tag_name().name()
            );
            assert!(n.attribute("src").is_none(), "{name}: src attribute");
            if let Some(h) = n.attribute("href") {
                assert!(h.starts_with('#'), "{name}: external link {h}");
            }
        }
        assert!(!text.contains("url("), "{name}: no external CSS resource");
        // Every figure holds a drawing; serial arms have the model sketch, the workspace map,
        // the move's kinematics, its dynamics/σ_min panel, the line's profile and (with
        // inertias) the tracking error; parallel robots the sketch, the workspace slices and
        // the platform line's actuator profile.
        let figures: Vec<_> = doc
            .descendants()
            .filter(|n| n.has_tag_name("figure"))
            .collect();
        for f in &figures {
            assert!(
                f.children().any(|c| c.has_tag_name("svg")),
                "{name}: figure without svg"
            );
        }
        let ids: Vec<&str> = figures.iter().filter_map(|f| f.attribute("id")).collect();
        let massless = kind == "serial"
            && arkad::model::robots::builtin(name)
                .unwrap()
                .body_inertias()
                .iter()
                .all(|b| b.mass == 0.0);
        let expected: &[&str] = match kind.as_str() {
            "serial" if massless => &[
                "sketch",
                "workspace-projections",
                "ptp-kinematics",
                "ptp-dynamics",
                "line-profile",
            ],
            // The TOPP move is drawn when its path is feasible (else the section says why).
            "serial" if by_id(&doc, "topp-torques").is_some() => &[
                "sketch",
                "workspace-projections",
                "ptp-kinematics",
                "ptp-dynamics",
                "line-profile",
                "topp-move",
                "tracking-error",
            ],
            "serial" => &[
                "sketch",
                "workspace-projections",
                "ptp-kinematics",
                "ptp-dynamics",
                "line-profile",
                "tracking-error",
            ],
            _ => &["sketch", "workspace-slices", "line-profile"],
        };
        assert_eq!(ids, expected, "{name}: figures");
        let svgs = doc.descendants().filter(|n| n.has_tag_name("svg")).count();
        assert_eq!(svgs, expected.len(), "{name}: one svg per figure");
        // Timing from the bench code, between the markers.
        let t = rows(&doc, "timing-table");
        let first = if kind == "serial" {
            "fk"
        } else if kind == "stewart" {
            "stewart_ik"
        } else {
            "delta_ik"
        };
        assert_eq!(t[0][0], first, "{name}: {t:?}");
        assert!(
            t.iter().all(|r| r[1].parse::<f64>().unwrap() > 0.0),
            "{name}: {t:?}"
        );
        let (b, e) = (
            text.find("<!-- timing:begin -->").unwrap(),
            text.find("<!-- timing:end -->").unwrap(),
        );
        assert!(
            b < text.find("id=\"timing\"").unwrap()
                && text.find("id=\"timing-table\"").unwrap() < e
        );
        let section_text = |id: &str| -> String {
            by_id(&doc, id)
                .unwrap()
                .descendants()
                .filter_map(|n| n.text())
                .collect()
        };
        match kind.as_str() {
            "serial" if massless => {
                assert!(
                    section_text("closed-loop").contains("no inertias"),
                    "{name} closed loop"
                );
                assert!(
                    section_text("trajectory").contains("No torques"),
                    "{name} torques"
                );
                assert!(by_id(&doc, "torque-sample").is_none());
                assert!(section_text("topp").contains("no inertias"), "{name} topp");
            }
            "serial" => {
                assert!(by_id(&doc, "torque-sample").is_some(), "{name}");
                // The TOPP move with its torque table, or the status of an infeasible path.
                let topp = section_text("topp");
                assert!(
                    by_id(&doc, "topp-torques").is_some()
                        || topp.contains("infeasible at grid point"),
                    "{name}: {topp}"
                );
                assert!(
                    section_text("closed-loop").contains("Status: completed"),
                    "{name}"
                );
            }
            _ => {
                assert!(
                    section_text("closed-loop").contains("Not available"),
                    "{name}"
                );
                assert!(
                    section_text("trajectory").contains("0 samples out of the limits"),
                    "{name}"
                );
                let trip = rows(&doc, "round-trip");
                assert_eq!(
                    trip[0][1], trip[1][1],
                    "{name}: every round trip recovered: {trip:?}"
                );
                assert!(
                    trip[2][1].parse::<f64>().unwrap() < 1e-9,
                    "{name}: {trip:?}"
                );
            }
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// The home pose, the limits, the masses and the torque at the middle of the move, as printed,
/// against the library (6 decimals printed, so half a unit of the 6th decimal).
#[test]
fn serial_report_numbers_are_the_librarys() {
    for name in ["puma560", "panda"] {
        let dir = scratch(&format!("numbers-{name}"));
        let text = report(name, &dir, &[]);
        let doc = parse(&text);
        let model = builtin(name).unwrap();
        let home = home_configuration(&model);
        let pose = rows(&doc, "home-pose");
        let q_home = numbers(&pose[0][1]);
        for k in 0..model.nq() {
            printed_as(q_home[k], home[k], 6, "home q");
        }
        let mut data = model.data();
        let ee = ee_pose(&model, &mut data, &home).unwrap();
        let p = numbers(&pose[1][1]);
        for a in 0..3 {
            printed_as(
                p[a],
                ee.translation.vector[a],
                6,
                &format!("{name} home position {a}"),
            );
        }
        let m = ee.to_homogeneous();
        for r in 0..3 {
            let row = numbers(&pose[3 + r][1]);
            for c in 0..4 {
                printed_as(row[c], m[(r, c)], 6, &format!("{name} pose ({r}, {c})"));
            }
        }
        let limits = rows(&doc, "joint-limits");
        assert_eq!(limits.len(), model.nq());
        for (k, row) in limits.iter().enumerate() {
            let l = &model.dof_joint(k).limits;
            printed_as(row[1].parse().unwrap(), l.lower, 6, "lower limit");
            printed_as(row[2].parse().unwrap(), l.upper, 6, "upper limit");
            match l.velocity {
                Some(v) => printed_as(row[3].parse().unwrap(), v, 6, "velocity limit"),
                None => assert_eq!(row[3], "–"),
            }
        }
        let masses = rows(&doc, "masses");
        for (row, body) in masses.iter().zip(model.body_inertias()) {
            printed_as(row[1].parse().unwrap(), body.mass, 6, "mass");
            printed_as(row[4].parse().unwrap(), body.com.z, 6, "com z");
        }
        let ptp = point_to_point(&model).unwrap();
        let mid = ptp.samples.t.len() / 2;
        let r = &ptp.samples.points[mid];
        let q: Vec<f64> = r.iter().map(|p| p.q).collect();
        let qd: Vec<f64> = r.iter().map(|p| p.qd).collect();
        let qdd: Vec<f64> = r.iter().map(|p| p.qdd).collect();
        let tau = rnea(&model, &mut data, &q, &qd, &qdd, &DynamicsOptions::FULL).unwrap();
        let printed = rows(&doc, "torque-sample");
        assert_eq!(printed.len(), model.nq());
        for (k, row) in printed.iter().enumerate() {
            printed_as(row[1].parse().unwrap(), q[k], 9, "q at mid-move");
            printed_as(
                row[4].parse().unwrap(),
                tau[k],
                6,
                &format!("{name} τ{}", k + 1),
            );
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn parallel_report_numbers_are_the_librarys() {
    let dir = scratch("numbers-stewart");
    let doc_text = report("stewart-6-6", &dir, &[]);
    let doc = parse(&doc_text);
    let hexapod = arkad::parallel::robots::stewart("stewart-6-6").unwrap();
    let ik = arkad::parallel::stewart_ik(&hexapod, hexapod.home()).unwrap();
    let lengths = numbers(&rows(&doc, "home-pose")[1][1]);
    for i in 0..6 {
        printed_as(lengths[i], ik.lengths[i], 6, "leg length");
    }
    let dir = scratch("numbers-delta");
    let doc_text = report("delta", &dir, &[]);
    let doc = parse(&doc_text);
    let delta = arkad::parallel::robots::delta("delta").unwrap();
    let ik = arkad::parallel::delta_ik(&delta, delta.home()).unwrap();
    let geometry = rows(&doc, "delta-geometry");
    printed_as(
        geometry[2][1].parse().unwrap(),
        delta.upper_arm(),
        6,
        "upper arm",
    );
    let angles = numbers(&geometry[6][1]);
    for i in 0..3 {
        printed_as(angles[i], ik.angles[i], 6, "home angle");
    }
}

/// The page minus its timing section.
fn without_timing(text: &str) -> String {
    let b = text.find("<!-- timing:begin -->").expect("timing begins");
    let e = text.find("<!-- timing:end -->").expect("timing ends");
    format!("{}{}", &text[..b], &text[e..])
}

#[test]
fn same_seed_same_report_outside_the_timing_section() {
    for robot in ["puma560", "stewart-6-3"] {
        let a = report(
            robot,
            &scratch(&format!("seed-a-{robot}")),
            &["--seed", "7"],
        );
        let b = report(
            robot,
            &scratch(&format!("seed-b-{robot}")),
            &["--seed", "7"],
        );
        assert_eq!(without_timing(&a), without_timing(&b), "{robot}");
        assert!(a.len() > 10_000);
    }
    // The seed is used: another one samples another workspace.
    let a = report("puma560", &scratch("seed-c"), &["--seed", "7"]);
    let c = report("puma560", &scratch("seed-d"), &["--seed", "8"]);
    assert_ne!(without_timing(&a), without_timing(&c));
}

#[test]
fn bad_input_is_one_line_and_exit_2() {
    let dir = scratch("bad");
    let d = dir.to_str().unwrap();
    let out = arkad(&["report", "no-such-robot", "--out", d]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_line(&out).contains("no-such-robot"));
    // --out below a regular file cannot be created.
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("a-file");
    std::fs::write(&file, "x").unwrap();
    let under = file.join("report");
    let out = arkad(&["report", "planar2r", "--out", under.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let line = stderr_line(&out);
    assert!(line.contains("--out"), "{line}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The `<polygon>`s of the visual geometry in each of the three views of the sketch, as
/// their fill colours.
fn sketch_polygons(doc: &roxmltree::Document) -> Vec<Vec<String>> {
    let sketch = by_id(doc, "sketch").expect("the sketch figure");
    sketch
        .descendants()
        .filter(|n| n.attribute("class") == Some("visual-geometry"))
        .map(|g| {
            g.children()
                .filter(|n| n.has_tag_name("polygon"))
                .map(|p| p.attribute("fill").unwrap().to_string())
                .collect()
        })
        .collect()
}

/// `#rrggbb` → [r, g, b].
fn rgb(fill: &str) -> [u8; 3] {
    let byte = |k: usize| u8::from_str_radix(&fill[1 + 2 * k..3 + 2 * k], 16).unwrap();
    [byte(0), byte(1), byte(2)]
}

#[test]
fn the_sketch_draws_the_visual_shapes_in_their_colours_under_the_skeleton() {
    let urdf = scratch("shapes.urdf");
    std::fs::write(
        &urdf,
        r#"<robot name="shapes">
  <material name="blue"><color rgba="0 0 1 1"/></material>
  <link name="base">
    <visual><origin xyz="0 0 0.05"/><geometry><box size="0.2 0.2 0.1"/></geometry><material name="blue"/></visual>
    <visual><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.05" length="0.2"/></geometry>
      <material name="red"><color rgba="1 0 0 1"/></material></visual>
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="arm">
    <visual><origin xyz="0.2 0 0"/><geometry><sphere radius="0.05"/></geometry></visual>
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="10" velocity="1"/></joint>
</robot>"#,
    )
    .unwrap();
    let dir = scratch("shapes");
    let text = report(urdf.to_str().unwrap(), &dir, &[]);
    let doc = parse(&text);
    let views = sketch_polygons(&doc);
    assert_eq!(views.len(), 3, "one layer of triangles per view");
    // Box 12, cylinder 16·4 − 4, sphere 16·8·2 less its 32 degenerate pole triangles.
    for fills in &views {
        assert_eq!(fills.len(), 12 + 60 + 224);
        let colours: Vec<[u8; 3]> = fills.iter().map(|f| rgb(f)).collect();
        assert!(
            colours.iter().any(|c| c[0] == 0 && c[1] == 0 && c[2] > 80),
            "blue box"
        );
        assert!(
            colours.iter().any(|c| c[0] > 80 && c[1] == 0 && c[2] == 0),
            "red cylinder"
        );
        assert!(
            colours
                .iter()
                .any(|c| c[0] > 50 && c[0] < c[2] && c[1] > 50),
            "grey sphere"
        );
    }
    // The skeleton is drawn after (over) the triangles of each view.
    let sketch = by_id(&doc, "sketch").unwrap();
    let order: Vec<&str> = sketch
        .descendants()
        .filter(|n| n.has_tag_name("polyline") || n.attribute("class") == Some("visual-geometry"))
        .map(|n| n.tag_name().name())
        .collect();
    assert_eq!(order[0], "g");
    assert_eq!(order[1], "polyline");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_panda_with_its_meshes_is_drawn_in_a_page_under_five_megabytes() {
    let urdf = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/robots/example-robot-data/robots/panda_description/urdf/panda.urdf"
    );
    let dir = scratch("panda-meshes");
    let text = report(urdf, &dir, &["--ee", "panda_hand_tcp"]);
    // The page limit the issue sets; the sketch is about a third of it.
    assert!(text.len() < 5_000_000, "{} bytes", text.len());
    let doc = parse(&text);
    let views = sketch_polygons(&doc);
    assert_eq!(views.len(), 3);
    for fills in &views {
        // 135 000 triangles in the DAE files, decimated to the budget but not to nothing.
        assert!(fills.len() > 1000 && fills.len() <= 6000, "{}", fills.len());
        // The panda's own colours: its white shells and its black joint caps.
        let colours: Vec<[u8; 3]> = fills.iter().map(|f| rgb(f)).collect();
        assert!(colours.iter().any(|c| c.iter().all(|&v| v > 200)), "white");
        assert!(colours.iter().any(|c| c.iter().all(|&v| v < 60)), "black");
    }
    // The self-collision section: one row per link pair the checker tests (20 for the panda
    // with its SRDF), fractions of the samples, and the joint-pair map.
    assert!(by_id(&doc, "self-collision").is_some());
    assert!(by_id(&doc, "self-collision-map").is_some());
    let pairs = rows(&doc, "self-collision-pairs");
    assert_eq!(pairs.len(), 20);
    let fractions: Vec<f64> = pairs.iter().map(|r| r[3].parse().unwrap()).collect();
    assert!(fractions.iter().all(|f| (0.0..=100.0).contains(f)));
    assert!(
        fractions.windows(2).all(|w| w[0] >= w[1]),
        "most frequent first"
    );
    // Uniform samples of the panda collide often (link0 against the hand, for one).
    assert!(fractions[0] > 1.0, "{pairs:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_model_without_collision_geometry_has_no_self_collision_section() {
    let urdf = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/robots/urdf/mobile_arm.urdf"
    );
    let dir = scratch("no-collision");
    let text = report(urdf, &dir, &["--ee", "tool_link"]);
    let doc = parse(&text);
    assert!(by_id(&doc, "workspace").is_some());
    assert!(by_id(&doc, "self-collision").is_none());
    assert!(!text.contains("Self-collision"));
    let _ = std::fs::remove_dir_all(&dir);
}

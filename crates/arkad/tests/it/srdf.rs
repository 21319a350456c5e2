//! SRDF (issue 17): the vendored Panda SRDF on the model, group tips, group states.

use arkad::model::srdf::{find_srdf, from_srdf_file, from_srdf_str};
use arkad::model::urdf::from_urdf_file;
use arkad_testkit::paths::data_dir;

fn panda_urdf() -> std::path::PathBuf {
    data_dir().join("robots/example-robot-data/robots/panda_description/urdf/panda.urdf")
}

#[test]
fn panda_srdf_is_found_and_read() {
    let urdf = panda_urdf();
    let full = from_urdf_file(&urdf).unwrap();
    let srdf = find_srdf(&urdf, full.name()).unwrap();
    assert!(srdf.ends_with("srdf/panda.srdf"));
    let s = from_srdf_file(&srdf, &full).unwrap();
    assert_eq!(s.groups.len(), 3);
    assert_eq!(s.group("arm").unwrap().joints.len(), 7);
    assert_eq!(s.group("arm_and_hand").unwrap().subgroups, ["arm", "hand"]);
    let st = s.group_state("default").unwrap();
    assert_eq!(st.group, "arm_and_hand");
    assert_eq!(st.values.len(), 8);
    assert_eq!(s.end_effectors[0].parent_link, "panda_hand_tcp");
    assert_eq!(s.disabled_collisions.len(), 35);
    let p = &s.disabled_collisions[0];
    assert!(s.collision_disabled(&p.link2, &p.link1));
    assert!(!s.collision_disabled("panda_link0", "panda_hand"));

    let model = full.with_semantics(s);
    // A group of joints ends at the child link of its deepest joint.
    assert_eq!(model.group_tip("arm").unwrap(), "panda_link7");
    // With the hand, the deepest link is the finger's.
    assert_eq!(model.group_tip("arm_and_hand").unwrap(), "panda_leftfinger");
    assert!(model
        .group_tip("legs")
        .unwrap_err()
        .to_string()
        .contains("arm_and_hand"));
    // The state on the full model sets every joint; on the arm chain, the finger is skipped.
    let q = model.group_state_q("default").unwrap();
    assert_eq!(q.len(), model.nq());
    let k = model
        .dof_names()
        .iter()
        .position(|n| *n == "panda_joint4")
        .unwrap();
    assert_eq!(q[k], -2.35619);
    let arm = model.reduced_to_chain("panda_link7", None).unwrap();
    assert!(arm.semantics().is_some(), "reduction keeps the SRDF");
    assert_eq!(arm.group_state_q("default").unwrap()[3], -2.35619);
}

#[test]
fn chains_and_bad_names() {
    let full = from_urdf_file(&panda_urdf()).unwrap();
    let text = r#"<robot name="panda">
  <group name="arm"><chain base_link="panda_link0" tip_link="panda_hand"/></group>
  <group name="tool"><link name="panda_hand"/></group>
  <end_effector name="hand" parent_link="panda_link8" group="tool" parent_group="arm"/>
  <group_state name="zero" group="arm"><joint name="panda_joint1" value="0"/></group_state>
</robot>"#;
    let s = from_srdf_str(text, "x.srdf", &full).unwrap();
    let m = full.clone().with_semantics(s);
    assert_eq!(m.group_tip("arm").unwrap(), "panda_hand");
    let e = m.group_state_q("zero").unwrap_err().to_string();
    assert!(e.contains("gives no value for joint 'panda_joint2'"), "{e}");
    for (from, to, needle) in [
        (
            "tip_link=\"panda_hand\"",
            "tip_link=\"nowhere\"",
            "x.srdf:2:",
        ),
        ("group=\"tool\"", "group=\"tools\"", "x.srdf:4:"),
        ("value=\"0\"", "value=\"abc\"", "x.srdf:5:"),
        (
            "joint name=\"panda_joint1\"",
            "joint name=\"j9\"",
            "x.srdf:5:",
        ),
    ] {
        let e = from_srdf_str(&text.replacen(from, to, 1), "x.srdf", &full)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with(needle), "{to}: {e}");
    }
}

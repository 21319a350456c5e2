//! Export (`arkad --export urdf`): any model as URDF with arkad extensions, written so that
//! loading it back gives the same kinematics and dynamics (see the [module
//! documentation](super)). `writeln!` into a `String` cannot fail, hence the ignored results.

use std::collections::HashSet;
use std::fmt::Write as _;

use nalgebra::{Matrix3, Rotation3, Vector3};

use super::ARKAD_NAMESPACE;
use crate::model::{Drive, Geometry, Joint, JointKind, JointLimits, Model, Shape, DEFAULT_GRAVITY};
use crate::spatial::Transform;

/// A float written so that it reads back to the same value (`inf` for infinities; `-0` as 0).
fn num(v: f64) -> String {
    if v == 0.0 {
        "0.0".to_string()
    } else {
        format!("{v:?}")
    }
}

/// Floats as [`num`] writes them, separated by spaces.
fn nums(v: &[f64]) -> String {
    v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(" ")
}

/// `s` with the five XML special characters escaped, for attribute values.
fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// Exactly the identity, so that an identity origin or tool is left out.
fn is_identity(t: &Transform) -> bool {
    t.translation.vector == Vector3::zeros() && *t.rotation.matrix() == Matrix3::identity()
}

/// Roll, pitch, yaw with `R = Rz(yaw)·Ry(pitch)·Rx(roll)`.
fn rpy_from_rotation(r: &Rotation3<f64>) -> [f64; 3] {
    crate::spatial::euler::rotation_to_rpy(r).primary
}

/// The `xyz` and `rpy` attributes of `t`.
fn xyz_rpy_attrs(t: &Transform) -> String {
    let p = t.translation.vector;
    format!(
        "xyz=\"{}\" rpy=\"{}\"",
        nums(&[p.x, p.y, p.z]),
        nums(&rpy_from_rotation(&t.rotation))
    )
}

/// The six `<inertia>` attributes of the symmetric tensor `i`.
fn inertia_attrs(i: &Matrix3<f64>) -> String {
    format!(
        "ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"",
        num(i[(0, 0)]),
        num(i[(0, 1)]),
        num(i[(0, 2)]),
        num(i[(1, 1)]),
        num(i[(1, 2)]),
        num(i[(2, 2)])
    )
}

/// `base`, or `base_2`, `base_3`, … when taken; the name returned is then taken.
fn unique(base: String, taken: &mut HashSet<String>) -> String {
    let mut name = base.clone();
    let mut k = 2;
    while taken.contains(&name) {
        name = format!("{base}_{k}");
        k += 1;
    }
    taken.insert(name.clone());
    name
}

/// Writes `model` as URDF with arkad extensions (see the [module documentation](super)), such
/// that [`from_urdf_str`](super::from_urdf_str) gives back the same kinematics and dynamics: every named frame's
/// world pose, the end-effector frame, tool and payload, body inertias, drives, limits and
/// mimic couplings (to rounding, ~1e-16, from the roll-pitch-yaw angles). Links are written
/// in frame order where the tree allows, so a loaded URDF keeps its frame order. Plain URDF
/// tools see the same kinematics and rigid-body dynamics, joint-side friction, and no motor
/// inertia, tool or payload.
pub fn to_urdf_string(model: &Model) -> String {
    let mut ex = Exporter::new(model);
    let _ = writeln!(ex.out, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        ex.out,
        "<!-- Written by arkad. The arkad:* elements are arkad extensions (motor-side drives, \
         tool, payload, end effector); other URDF tools ignore them. -->"
    );
    let _ = writeln!(
        ex.out,
        "<robot name=\"{}\" xmlns:arkad=\"{ARKAD_NAMESPACE}\">",
        escape(model.name())
    );
    let root = link_xml(model, &ex.link_name[0], Some(0), "");
    ex.out.push_str(&root);
    for k in 1..ex.nf {
        ex.ensure(k);
    }
    ex.joints_through(model.njoints());
    let out = &mut ex.out;
    let _ = writeln!(
        out,
        "  <arkad:end_effector link=\"{}\"/>",
        escape(&model.frames()[model.ee_frame()].name)
    );
    if !is_identity(model.tool()) {
        let _ = writeln!(out, "  <arkad:tool {}/>", xyz_rpy_attrs(model.tool()));
    }
    if let Some(p) = model.payload() {
        let _ = writeln!(
            out,
            "  <arkad:payload mass=\"{}\" xyz=\"{}\" {}/>",
            num(p.mass),
            nums(p.com.as_slice()),
            inertia_attrs(&p.inertia_com)
        );
    }
    if *model.gravity() != Vector3::from(DEFAULT_GRAVITY) {
        let _ = writeln!(
            out,
            "  <arkad:gravity xyz=\"{}\"/>",
            nums(model.gravity().as_slice())
        );
    }
    let _ = writeln!(out, "</robot>");
    ex.out
}

/// The state of [`to_urdf_string`]. Links are numbered: ids below `nf` are the model's
/// frames, id `nf + i` is the link made for body `i` when no frame sits at its origin.
struct Exporter<'m> {
    model: &'m Model,
    nf: usize,
    /// Each body's link id.
    body_link: Vec<usize>,
    /// For each frame, the joint whose body link it is.
    body_of_frame: Vec<Option<usize>>,
    link_name: Vec<String>,
    /// The URDF parent link of each frame written on a fixed joint.
    fixed_parent: Vec<usize>,
    /// The URDF parent link of each joint.
    joint_parent: Vec<usize>,
    emitted: Vec<bool>,
    /// Joints below this index are written.
    next_joint: usize,
    taken_joints: HashSet<String>,
    out: String,
}

impl<'m> Exporter<'m> {
    fn new(model: &'m Model) -> Self {
        let frames = model.frames();
        let joints = model.joints();
        let (nf, n) = (frames.len(), joints.len());
        let body_frame = body_frames(model);
        let mut taken_links: HashSet<String> = frames.iter().map(|f| f.name.clone()).collect();
        let mut link_name: Vec<String> = frames.iter().map(|f| f.name.clone()).collect();
        let mut body_of_frame = vec![None; nf];
        for (i, bf) in body_frame.iter().enumerate() {
            let name = match bf {
                Some(k) => {
                    body_of_frame[*k] = Some(i);
                    frames[*k].name.clone()
                }
                None => unique(format!("body{}", i + 1), &mut taken_links),
            };
            link_name.push(name);
        }
        let body_link: Vec<usize> = (0..n).map(|i| body_frame[i].unwrap_or(nf + i)).collect();
        let carrier = |b: Option<usize>| b.map_or(0, |i| body_link[i]);
        // A frame hangs from its parent_frame when that is on the same body (and cannot close
        // a loop), otherwise from its body's link; a body link from its parent_frame when
        // that is on the parent body, otherwise from the parent body's link.
        let fixed_parent: Vec<usize> = (0..nf)
            .map(|k| {
                let b = frames[k].parent;
                frames[k]
                    .parent_frame
                    .filter(|&p| {
                        p < nf
                            && p != k
                            && frames[p].parent == b
                            && (p < k || p == 0 || body_of_frame[p].is_some())
                    })
                    .unwrap_or_else(|| carrier(b))
            })
            .collect();
        let joint_parent: Vec<usize> = (0..n)
            .map(|i| {
                let pb = joints[i].parent;
                body_frame[i]
                    .and_then(|k| frames[k].parent_frame)
                    .filter(|&p| p < nf && frames[p].parent == pb)
                    .unwrap_or_else(|| carrier(pb))
            })
            .collect();
        let mut emitted = vec![false; nf + n];
        emitted[0] = true;
        Self {
            model,
            nf,
            body_link,
            body_of_frame,
            link_name,
            fixed_parent,
            joint_parent,
            emitted,
            next_joint: 0,
            taken_joints: joints.iter().map(|j| j.name.clone()).collect(),
            out: String::new(),
        }
    }

    /// The pose of link `id` in its body's frame.
    fn pose_in_body(&self, id: usize) -> Transform {
        if id < self.nf {
            self.model.frames()[id].joint_from_frame
        } else {
            Transform::identity()
        }
    }

    /// `parent_from_child` from both poses in the body frame.
    fn relative(&self, parent: usize, body_from_child: &Transform) -> Transform {
        let body_from_parent = self.pose_in_body(parent);
        if is_identity(&body_from_parent) {
            *body_from_child
        } else {
            body_from_parent.inverse() * body_from_child
        }
    }

    /// Writes link `id` and everything it hangs from: the fixed joints down to it, and the
    /// movable joints (in model order) up to the one whose body carries it.
    fn ensure(&mut self, id: usize) {
        let mut chain = Vec::new();
        let mut cur = id;
        while !self.emitted[cur] {
            let body = if cur < self.nf {
                self.body_of_frame[cur]
            } else {
                Some(cur - self.nf)
            };
            if let Some(i) = body {
                self.joints_through(i + 1);
                break;
            }
            chain.push(cur);
            cur = self.fixed_parent[cur];
        }
        for &k in chain.iter().rev() {
            if !self.emitted[k] {
                self.write_fixed(k);
                self.emitted[k] = true;
            }
        }
    }

    /// Writes the movable joints below index `end`.
    fn joints_through(&mut self, end: usize) {
        while self.next_joint < end {
            let i = self.next_joint;
            self.next_joint += 1;
            self.ensure(self.joint_parent[i]);
            self.write_joint(i);
            self.emitted[self.body_link[i]] = true;
        }
    }

    /// Writes frame `k` as a link on a fixed joint under its URDF parent.
    fn write_fixed(&mut self, k: usize) {
        let frame = &self.model.frames()[k];
        let parent = self.fixed_parent[k];
        let name = unique(
            format!("{}_fixed_joint", frame.name),
            &mut self.taken_joints,
        );
        let origin = xyz_rpy_attrs(&self.relative(parent, &frame.joint_from_frame));
        let link = link_xml(self.model, &self.link_name[k], Some(k), "");
        let out = &mut self.out;
        out.push_str(&link);
        let _ = writeln!(out, "  <joint name=\"{}\" type=\"fixed\">", escape(&name));
        let _ = writeln!(out, "    <origin {origin}/>");
        let _ = writeln!(
            out,
            "    <parent link=\"{}\"/>",
            escape(&self.link_name[parent])
        );
        let _ = writeln!(out, "    <child link=\"{}\"/>", escape(&self.link_name[k]));
        let _ = writeln!(out, "  </joint>");
    }

    /// Writes movable joint `i` with its body's link before it.
    fn write_joint(&mut self, i: usize) {
        let model = self.model;
        let joint = &model.joints()[i];
        let parent = self.joint_parent[i];
        let child = self.body_link[i];
        let origin = xyz_rpy_attrs(&self.relative(parent, &joint.parent_from_joint));
        self.write_body_link(i);
        let continuous = is_continuous(joint);
        let type_name = if continuous {
            "continuous"
        } else {
            joint.kind.name()
        };
        let out = &mut self.out;
        let _ = writeln!(
            out,
            "  <joint name=\"{}\" type=\"{type_name}\">",
            escape(&joint.name)
        );
        let _ = writeln!(out, "    <origin {origin}/>");
        let _ = writeln!(
            out,
            "    <parent link=\"{}\"/>",
            escape(&self.link_name[parent])
        );
        let _ = writeln!(
            out,
            "    <child link=\"{}\"/>",
            escape(&self.link_name[child])
        );
        let _ = writeln!(out, "    <axis xyz=\"{}\"/>", nums(joint.axis().as_slice()));
        write_limit(out, &joint.limits, continuous);
        write_dynamics(out, &joint.drive);
        write_coupling(out, model, joint);
        write_joint_extensions(out, joint);
        let lf = model.link_frames()[i];
        if lf != child {
            let _ = writeln!(
                out,
                "    <arkad:joint_frame link=\"{}\"/>",
                escape(&model.frames()[lf].name)
            );
        }
        let _ = writeln!(out, "  </joint>");
    }

    /// Writes body `i`'s link, with the whole body inertia as its `<inertial>` (none when
    /// the body has no mass and its centre of mass is at the origin).
    fn write_body_link(&mut self, i: usize) {
        let k = self.body_link[i];
        let b = &self.model.link_inertias()[i];
        let mut inertial = String::new();
        if !(b.is_zero() && b.com == Vector3::zeros()) {
            let _ = writeln!(inertial, "    <inertial>");
            let _ = writeln!(
                inertial,
                "      <origin xyz=\"{}\" rpy=\"0 0 0\"/>",
                nums(b.com.as_slice())
            );
            let _ = writeln!(inertial, "      <mass value=\"{}\"/>", num(b.mass));
            let _ = writeln!(
                inertial,
                "      <inertia {}/>",
                inertia_attrs(&b.inertia_com)
            );
            let _ = writeln!(inertial, "    </inertial>");
        }
        let frame = (k < self.nf).then_some(k);
        let link = link_xml(self.model, &self.link_name[k], frame, &inertial);
        self.out.push_str(&link);
    }
}

/// A `<link>` called `name` holding `inner` (an `<inertial>`, or nothing) and the visual and
/// collision elements of `frame`, whose frame is the link's.
fn link_xml(model: &Model, name: &str, frame: Option<usize>, inner: &str) -> String {
    let geometry = frame.and_then(|k| model.geometry().iter().find(|g| g.frame == k));
    let name = escape(name);
    if inner.is_empty() && geometry.is_none() {
        return format!("  <link name=\"{name}\"/>\n");
    }
    let mut out = format!("  <link name=\"{name}\">\n{inner}");
    if let Some(g) = geometry {
        for v in &g.visuals {
            write_geometry(&mut out, "visual", v);
        }
        for c in &g.collisions {
            write_geometry(&mut out, "collision", c);
        }
    }
    out.push_str("  </link>\n");
    out
}

/// One `<visual>` or `<collision>` element (`tag`), with its material when it has one.
fn write_geometry(out: &mut String, tag: &str, g: &Geometry) {
    match &g.name {
        Some(n) => {
            let _ = writeln!(out, "    <{tag} name=\"{}\">", escape(n));
        }
        None => {
            let _ = writeln!(out, "    <{tag}>");
        }
    }
    let _ = writeln!(out, "      <origin {}/>", xyz_rpy_attrs(&g.origin));
    let shape = match &g.shape {
        Shape::Box { size } => format!("<box size=\"{}\"/>", nums(size)),
        Shape::Cylinder { radius, length } => format!(
            "<cylinder radius=\"{}\" length=\"{}\"/>",
            num(*radius),
            num(*length)
        ),
        Shape::Sphere { radius } => format!("<sphere radius=\"{}\"/>", num(*radius)),
        Shape::Mesh(m) => format!(
            "<mesh filename=\"{}\" scale=\"{}\"/>",
            escape(&m.uri),
            nums(&m.scale)
        ),
    };
    let _ = writeln!(out, "      <geometry>{shape}</geometry>");
    if let Some(m) = &g.material {
        let name = m
            .name
            .as_ref()
            .map(|n| format!(" name=\"{}\"", escape(n)))
            .unwrap_or_default();
        let _ = writeln!(out, "      <material{name}>");
        if let Some(c) = m.rgba {
            let _ = writeln!(out, "        <color rgba=\"{}\"/>", nums(&c));
        }
        if let Some(t) = &m.texture {
            let _ = writeln!(out, "        <texture filename=\"{}\"/>", escape(t));
        }
        let _ = writeln!(out, "      </material>");
    }
    let _ = writeln!(out, "    </{tag}>");
}

/// Each body's link frame: the frame at the body origin, preferring the joint's reported
/// frame, else `None` (a new link `body{i}` is written).
fn body_frames(model: &Model) -> Vec<Option<usize>> {
    let frames = model.frames();
    (0..model.joints().len())
        .map(|i| {
            let at_origin =
                |k: usize| frames[k].parent == Some(i) && is_identity(&frames[k].joint_from_frame);
            let lf = model.link_frames()[i];
            if at_origin(lf) {
                Some(lf)
            } else {
                (1..frames.len()).find(|&k| at_origin(k))
            }
        })
        .collect()
}

/// A revolute joint with no position limits, written as URDF's `continuous`.
fn is_continuous(joint: &Joint) -> bool {
    let l = &joint.limits;
    joint.kind == JointKind::Revolute && l.lower == f64::NEG_INFINITY && l.upper == f64::INFINITY
}

/// `<limit>`: the position limits (not for a continuous joint), effort and velocity; nothing
/// when none applies.
fn write_limit(out: &mut String, l: &JointLimits, continuous: bool) {
    let mut limit = String::new();
    if !continuous {
        let _ = write!(
            limit,
            " lower=\"{}\" upper=\"{}\"",
            num(l.lower),
            num(l.upper)
        );
    }
    if let Some(e) = l.effort {
        let _ = write!(limit, " effort=\"{}\"", num(e));
    }
    if let Some(v) = l.velocity {
        let _ = write!(limit, " velocity=\"{}\"", num(v));
    }
    if !limit.is_empty() {
        let _ = writeln!(out, "    <limit{limit}/>");
    }
}

/// `<dynamics>`: the drive's friction on the joint side, `damping = G²·B` and
/// `friction = |G|·(Tc₊ − Tc₋)/2`, for tools that read no `<arkad:drive>`.
fn write_dynamics(out: &mut String, d: &Drive) {
    let damping = d.gear_ratio * d.gear_ratio * d.viscous;
    let friction = d.gear_ratio.abs() * 0.5 * (d.coulomb[0] - d.coulomb[1]);
    if damping != 0.0 || friction != 0.0 {
        let _ = writeln!(
            out,
            "    <dynamics damping=\"{}\" friction=\"{}\"/>",
            num(damping),
            num(friction)
        );
    }
}

/// `<mimic>` when the joint follows another joint's configuration index, else
/// `<arkad:coupling>` when its own coupling is not the identity.
fn write_coupling(out: &mut String, model: &Model, joint: &Joint) {
    let c = &joint.coupling;
    let master = model.dof_joint(c.index);
    if master.name != joint.name {
        let _ = writeln!(
            out,
            "    <mimic joint=\"{}\" multiplier=\"{}\" offset=\"{}\"/>",
            escape(&master.name),
            num(c.multiplier),
            num(c.offset)
        );
    } else if c.multiplier != 1.0 || c.offset != 0.0 {
        let _ = writeln!(
            out,
            "    <arkad:coupling multiplier=\"{}\" offset=\"{}\"/>",
            num(c.multiplier),
            num(c.offset)
        );
    }
}

/// `<arkad:drive>` (when not the default) and `<arkad:limit>` (acceleration and jerk).
fn write_joint_extensions(out: &mut String, joint: &Joint) {
    let d = &joint.drive;
    if *d != Drive::default() {
        let _ = writeln!(
            out,
            "    <arkad:drive motor_inertia=\"{}\" gear_ratio=\"{}\" viscous=\"{}\" coulomb_pos=\"{}\" coulomb_neg=\"{}\"/>",
            num(d.motor_inertia),
            num(d.gear_ratio),
            num(d.viscous),
            num(d.coulomb[0]),
            num(d.coulomb[1])
        );
    }
    let l = &joint.limits;
    let mut ext = String::new();
    if let Some(a) = l.acceleration {
        let _ = write!(ext, " acceleration=\"{}\"", num(a));
    }
    if let Some(j) = l.jerk {
        let _ = write!(ext, " jerk=\"{}\"", num(j));
    }
    if !ext.is_empty() {
        let _ = writeln!(out, "    <arkad:limit{ext}/>");
    }
}

#[cfg(test)]
mod tests {
    use super::rpy_from_rotation;
    use crate::spatial::{rot_x, rot_y, rot_z};

    #[test]
    fn rpy_round_trips_including_gimbal_lock() {
        let angles = [
            -3.0,
            -std::f64::consts::FRAC_PI_2,
            -1.2,
            -0.3,
            0.0,
            0.4,
            std::f64::consts::FRAC_PI_2,
            2.5,
            3.1,
        ];
        for &r in &angles {
            for &p in &angles {
                for &y in &angles {
                    for dp in [0.0, 1e-9, -1e-12, 6e-17] {
                        let rot = rot_z(y) * rot_y(p + dp) * rot_x(r);
                        let [rr, pp, yy] = rpy_from_rotation(&rot);
                        let back = rot_z(yy) * rot_y(pp) * rot_x(rr);
                        let err = (back.matrix() - rot.matrix()).abs().max();
                        assert!(err < 1e-15, "rpy ({r}, {p}+{dp}, {y}): error {err:e}");
                    }
                }
            }
        }
    }
}

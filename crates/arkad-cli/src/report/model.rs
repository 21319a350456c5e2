//! The model section of a serial robot: DH table or joint list, limits, masses, the home pose
//! and a kinematic sketch in three orthographic views.

use arkad::kinematics::{forward_kinematics, update_frames};
use arkad::model::{DhConvention, JointKind};
use arkad::spatial::rotation_to_rpy;
use arkad::Model;
use nalgebra::Vector3;

use super::html::{num, opt, Page, Table};
use crate::render::parallel::{draw_shaded, Shape};
use crate::render::shaded::{visual_triangles, Triangle, MAX_TRIANGLES};
use crate::CliError;

/// What the kinematic sketch shows.
const SKETCH_CAPTION: &str = "Kinematic sketch at the home configuration: links (black) through the joint origins, joint axes (revolute orange, prismatic purple), end-effector frame x red, y green, z blue.";

/// Writes the section.
pub fn section(
    page: &mut Page,
    model: &Model,
    home: &[f64],
    has_dynamics: bool,
) -> Result<(), CliError> {
    page.section("model", "The model");
    let ee = &model.frames()[model.ee_frame()].name;
    let g = model.gravity();
    page.p(&format!(
        "{}: {}. {} joints ({}), end effector {ee}, gravity [{}, {}, {}] m/s², total mass {} kg.",
        model.name(),
        model.description(),
        model.nq(),
        model.dof_names().join(", "),
        g.x,
        g.y,
        g.z,
        num(model.total_mass(), 4)
    ));
    if let Some(dh) = model.dh() {
        let formula = match dh.convention {
            DhConvention::Standard => "A = Rz(θ)·Tz(d)·Tx(a)·Rx(α)",
            DhConvention::Modified => "A = Rx(α)·Tx(a)·Rz(θ)·Tz(d)",
        };
        page.table(&Table {
            id: "dh-table",
            caption: &format!("{} DH table, {formula} (m, rad)", dh.convention.name()),
            header: ["joint", "type", "a", "α", "d", "θ", "offset"]
                .map(String::from)
                .to_vec(),
            rows: dh
                .links
                .iter()
                .enumerate()
                .map(|(i, l)| {
                    vec![
                        (i + 1).to_string(),
                        l.kind.name().to_string(),
                        num(l.a, 6),
                        num(l.alpha, 6),
                        num(l.d, 6),
                        num(l.theta, 6),
                        num(l.offset, 6),
                    ]
                })
                .collect(),
        });
    } else {
        page.table(&Table {
            id: "joint-list",
            caption: "Joints, root to tip (axis in the joint frame)",
            header: ["joint", "name", "type", "axis"].map(String::from).to_vec(),
            rows: (0..model.nq())
                .map(|k| {
                    let j = model.dof_joint(k);
                    let a = j.axis();
                    vec![
                        (k + 1).to_string(),
                        j.name.clone(),
                        j.kind.name().to_string(),
                        format!("[{}, {}, {}]", num(a.x, 3), num(a.y, 3), num(a.z, 3)),
                    ]
                })
                .collect(),
        });
    }
    page.table(&Table {
        id: "joint-limits",
        caption: "Joint limits (rad, rad/s, … for revolute joints; m, m/s, … for prismatic; effort N·m or N; – none given)",
        header: ["joint", "q min", "q max", "q̇ max", "q̈ max", "q⃛ max", "effort"]
            .map(String::from)
            .to_vec(),
        rows: (0..model.nq())
            .map(|k| {
                let l = &model.dof_joint(k).limits;
                let bound = |v: f64| if v.is_finite() { num(v, 6) } else { "–".into() };
                vec![
                    (k + 1).to_string(),
                    bound(l.lower),
                    bound(l.upper),
                    opt(l.velocity, 6),
                    opt(l.acceleration, 6),
                    opt(l.jerk, 6),
                    opt(l.effort, 6),
                ]
            })
            .collect(),
    });
    let bodies = model.body_inertias();
    page.table(&Table {
        id: "masses",
        caption: "Bodies: mass (kg) and centre of mass (m, joint frame); drives: motor inertia Jm (kg·m²), gear ratio G, viscous B, Coulomb Tc (motor side)",
        header: ["joint", "mass", "com x", "com y", "com z", "Jm", "G", "B", "Tc+", "Tc−"]
            .map(String::from)
            .to_vec(),
        rows: model
            .joints()
            .iter()
            .enumerate()
            .map(|(i, j)| {
                let b = &bodies[i];
                let d = &j.drive;
                vec![
                    (i + 1).to_string(),
                    num(b.mass, 6),
                    num(b.com.x, 6),
                    num(b.com.y, 6),
                    num(b.com.z, 6),
                    format!("{:.4e}", d.motor_inertia),
                    num(d.gear_ratio, 4),
                    format!("{:.4e}", d.viscous),
                    num(d.coulomb[0], 4),
                    num(d.coulomb[1], 4),
                ]
            })
            .collect(),
    });
    if !has_dynamics {
        page.note(&format!(
            "{} has no inertias (a kinematic model): the dynamics sections below say so instead of showing torques.",
            model.name()
        ));
    }
    let mut data = model.data();
    forward_kinematics(model, &mut data, home)?;
    update_frames(model, &mut data);
    let pose = data.world_from_ee;
    let p = pose.translation.vector;
    let rpy = rotation_to_rpy(&pose.rotation).primary;
    let m = pose.to_homogeneous();
    let mut rows = vec![
        vec![
            "q (home)".to_string(),
            home.iter()
                .map(|v| num(*v, 6))
                .collect::<Vec<_>>()
                .join(", "),
        ],
        vec![
            "position (m)".to_string(),
            format!("{}, {}, {}", num(p.x, 6), num(p.y, 6), num(p.z, 6)),
        ],
        vec![
            "roll, pitch, yaw (rad)".to_string(),
            format!("{}, {}, {}", num(rpy[0], 6), num(rpy[1], 6), num(rpy[2], 6)),
        ],
    ];
    for r in 0..3 {
        rows.push(vec![
            format!("pose row {}", r + 1),
            (0..4)
                .map(|c| num(m[(r, c)], 6))
                .collect::<Vec<_>>()
                .join(", "),
        ]);
    }
    page.table(&Table {
        id: "home-pose",
        caption: "End-effector pose at the home configuration (0 where the limits allow it, else the middle of the limits)",
        header: vec!["quantity".into(), "value".into()],
        rows,
    });
    let triangles = visual_triangles(model, &data);
    let caption = if triangles.is_empty() {
        SKETCH_CAPTION.to_string()
    } else {
        format!(
            "The robot at the home configuration: its visual geometry (the URDF's meshes and shapes in their colours, flat shaded, decimated to at most {MAX_TRIANGLES} triangles a view), and over it the {}{}",
            SKETCH_CAPTION[..1].to_lowercase(),
            &SKETCH_CAPTION[1..]
        )
    };
    page.figure("sketch", &sketch(model, &data, triangles), &caption);
    page.end_section();
    Ok(())
}

/// The three views: the visual geometry's `triangles` (none: the sketch alone), the skeleton
/// on top.
fn sketch(model: &Model, data: &arkad::Data, triangles: Vec<Triangle>) -> String {
    let chain = model.chain_to_frame(model.ee_frame());
    let ee = data.world_from_ee;
    let mut links = vec![Vector3::zeros()];
    links.extend(
        chain
            .iter()
            .map(|&i| data.world_from_joint[i].translation.vector),
    );
    links.push(ee.translation.vector);
    let reach = links.iter().map(|p| p.norm()).fold(0.1, f64::max);
    let h = 0.08 * reach;
    let mut shapes = vec![Shape {
        points: links,
        colour: "#222",
        width: 3.0,
        closed: false,
    }];
    for &i in &chain {
        let j = &model.joints()[i];
        let pose = &data.world_from_joint[i];
        let a = pose.rotation * j.axis().as_ref();
        let o = pose.translation.vector;
        shapes.push(Shape {
            points: vec![o - h * a, o + h * a],
            colour: match j.kind {
                JointKind::Revolute => "#e07000",
                JointKind::Prismatic => "#8040c0",
            },
            width: 2.0,
            closed: false,
        });
    }
    let o = ee.translation.vector;
    for (k, colour) in ["#d00", "#090", "#00d"].into_iter().enumerate() {
        let axis: Vector3<f64> = ee.rotation * Vector3::ith(k, 1.0);
        shapes.push(Shape {
            points: vec![o, o + 1.5 * h * axis],
            colour,
            width: 2.0,
            closed: false,
        });
    }
    draw_shaded(triangles, &shapes, &format!("{} at home", model.name()))
}

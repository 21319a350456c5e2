//! `arkad info --geometry`: each link's visual and collision elements, and the SRDF summary
//! that `arkad info` prints.

use arkad::model::{Geometry, Shape};
use arkad::Model;
use serde_json::{json, Value};

use crate::output::{print_json, rows};
use crate::CliResult;

/// The JSON of one element: type, size, radius, length, uri, path, scale, origin (4×4),
/// triangles and aabb (in the link frame, after scale and origin); absent fields are null.
fn element_json(g: &Geometry) -> Value {
    let mut v = json!({
        "type": g.shape.kind(),
        "size": null, "radius": null, "length": null,
        "uri": null, "path": null, "scale": null, "triangles": null,
        "origin": rows(&g.origin),
        "aabb": g.aabb(),
    });
    match &g.shape {
        Shape::Box { size } => v["size"] = json!(size),
        Shape::Cylinder { radius, length } => {
            v["radius"] = json!(radius);
            v["length"] = json!(length);
        }
        Shape::Sphere { radius } => v["radius"] = json!(radius),
        Shape::Mesh(m) => {
            v["uri"] = json!(m.uri);
            v["path"] = json!(m.path.as_ref().map(|p| p.display().to_string()));
            v["scale"] = json!(m.scale);
            v["triangles"] = json!(g.triangle_count());
        }
        _ => {}
    }
    v
}

/// `{"links": [{"name", "visuals", "collisions"}], "warnings": [...]}`.
pub fn geometry_json(model: &Model, warnings: &[String]) -> Value {
    let links: Vec<Value> = model
        .geometry()
        .iter()
        .map(|l| {
            json!({
                "name": l.link,
                "visuals": l.visuals.iter().map(element_json).collect::<Vec<_>>(),
                "collisions": l.collisions.iter().map(element_json).collect::<Vec<_>>(),
            })
        })
        .collect();
    json!({"links": links, "warnings": warnings})
}

/// One line for an element: its shape and numbers, its box in the link frame.
fn element_line(g: &Geometry) -> String {
    let shape = match &g.shape {
        Shape::Box { size } => format!("box {} × {} × {} m", size[0], size[1], size[2]),
        Shape::Cylinder { radius, length } => format!("cylinder r {radius} m, length {length} m"),
        Shape::Sphere { radius } => format!("sphere r {radius} m"),
        Shape::Mesh(m) => format!(
            "mesh {} ({}{})",
            m.uri,
            m.path
                .as_ref()
                .map_or("not resolved".to_string(), |p| p.display().to_string()),
            g.triangle_count()
                .map_or(String::new(), |n| format!(", {n} triangles"))
        ),
        _ => g.shape.kind().to_string(),
    };
    match g.aabb() {
        Some([lo, hi]) => format!(
            "{shape}; box [{:.4}, {:.4}, {:.4}]..[{:.4}, {:.4}, {:.4}] m",
            lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]
        ),
        None => shape,
    }
}

/// Prints the geometry (text or JSON), the warnings to stderr in text mode.
pub fn print_geometry(model: &Model, warnings: &[String], json: bool) -> CliResult {
    if json {
        return print_json(&geometry_json(model, warnings));
    }
    for w in warnings {
        eprintln!("warning: {w}");
    }
    outln!(
        "{}: geometry of {} links (poses in each link's frame)",
        model.name(),
        model.geometry().len()
    )?;
    for l in model.geometry() {
        outln!("{}:", l.link)?;
        for (role, list) in [("visual", &l.visuals), ("collision", &l.collisions)] {
            for g in list {
                outln!("  {role:<9} {}", element_line(g))?;
            }
        }
    }
    Ok(())
}

/// The SRDF's groups, states, end effectors and disabled pairs as JSON (null without one).
pub fn semantics_json(model: &Model) -> Value {
    let Some(s) = model.semantics() else {
        return Value::Null;
    };
    json!({
        "source": s.source,
        "groups": s.groups.iter().map(|g| json!({
            "name": g.name,
            "chains": g.chains.iter().map(|(b, t)| json!({"base_link": b, "tip_link": t})).collect::<Vec<_>>(),
            "joints": g.joints, "links": g.links, "subgroups": g.subgroups,
            "tip": model.group_tip(&g.name).ok(),
        })).collect::<Vec<_>>(),
        "group_states": s.group_states.iter().map(|st| json!({
            "name": st.name, "group": st.group,
            "values": st.values.iter().map(|(j, v)| json!({"joint": j, "value": v})).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "end_effectors": s.end_effectors.iter().map(|e| json!({
            "name": e.name, "parent_link": e.parent_link, "group": e.group, "parent_group": e.parent_group,
        })).collect::<Vec<_>>(),
        "disabled_collisions": s.disabled_collisions.iter().map(|p| json!({
            "link1": p.link1, "link2": p.link2, "reason": p.reason,
        })).collect::<Vec<_>>(),
    })
}

/// The SRDF summary lines of `arkad info`.
pub fn print_semantics(model: &Model) -> CliResult {
    let Some(s) = model.semantics() else {
        return Ok(());
    };
    outln!("\nSRDF {}:", s.source)?;
    for g in &s.groups {
        let tip = model
            .group_tip(&g.name)
            .map_or(String::new(), |t| format!(", tip {t}"));
        let mut parts = Vec::new();
        parts.extend(g.chains.iter().map(|(b, t)| format!("chain {b} → {t}")));
        if !g.joints.is_empty() {
            parts.push(format!("joints {}", g.joints.join(", ")));
        }
        if !g.links.is_empty() {
            parts.push(format!("links {}", g.links.join(", ")));
        }
        if !g.subgroups.is_empty() {
            parts.push(format!("groups {}", g.subgroups.join(", ")));
        }
        outln!("  group {}: {}{tip}", g.name, parts.join("; "))?;
    }
    for st in &s.group_states {
        let values: Vec<String> = st.values.iter().map(|(j, v)| format!("{j}={v}")).collect();
        outln!(
            "  state {} (group {}): {}",
            st.name,
            st.group,
            values.join(", ")
        )?;
    }
    for e in &s.end_effectors {
        outln!(
            "  end effector {}: group {} on link {}{}",
            e.name,
            e.group,
            e.parent_link,
            e.parent_group
                .as_ref()
                .map_or(String::new(), |g| format!(" of group {g}"))
        )?;
    }
    outln!(
        "  {} link pairs with collision checking disabled",
        s.disabled_collisions.len()
    )?;
    Ok(())
}

//! Formatting shared by the commands: poses as matrix, position, RPY, quaternion, axis-angle.

/// `println!` that reports a failed write (a closed pipe, a full disk) as a
/// [`CliError::Output`](crate::CliError::Output) instead of panicking: `outln!(…)?`.
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout().lock(), $($arg)*).map_err(crate::CliError::from)
    }};
}

/// `print!` counterpart of [`outln!`].
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        write!(std::io::stdout().lock(), $($arg)*).map_err(crate::CliError::from)
    }};
}

use arkad::spatial::rotation_to_axis_angle;
use arkad::spatial::rotation_to_rpy;
use arkad::spatial::{quat_from_rotation, quat_to_wxyz};
use arkad::spatial::{Transform, TransformExt};
use serde_json::{json, Value};

/// A pose in every representation arkad prints.
pub struct PoseSummary {
    pub rows: [[f64; 4]; 4],
    pub position: [f64; 3],
    pub rpy: [f64; 3],
    pub quaternion_wxyz: [f64; 4],
    pub axis: [f64; 3],
    pub angle: f64,
}

impl PoseSummary {
    /// Every representation of `pose`; angles in degrees with `deg`.
    pub fn new(pose: &Transform, deg: bool) -> Self {
        let k = if deg {
            180.0 / std::f64::consts::PI
        } else {
            1.0
        };
        let rpy = rotation_to_rpy(&pose.rotation).primary;
        let aa = rotation_to_axis_angle(&pose.rotation);
        Self {
            rows: pose.to_rows(),
            position: pose.translation.vector.into(),
            rpy: rpy.map(|a| a * k),
            quaternion_wxyz: quat_to_wxyz(&quat_from_rotation(&pose.rotation)),
            axis: (*aa.axis.as_ref()).into(),
            angle: aa.angle * k,
        }
    }

    /// The JSON object of `arkad fk --json`.
    pub fn to_json(&self) -> Value {
        json!({
            "pose": self.rows,
            "position": self.position,
            "rpy": self.rpy,
            "quaternion_wxyz": self.quaternion_wxyz,
            "axis_angle": { "axis": self.axis, "angle": self.angle },
        })
    }

    /// Human-readable lines.
    pub fn to_text(&self, deg: bool) -> String {
        let unit = if deg { "deg" } else { "rad" };
        let mut s = String::new();
        for row in &self.rows {
            s.push_str(&format!(
                "  [{}]\n",
                row.map(|v| format!("{:>10.6}", clean(v))).join(" ")
            ));
        }
        s.push_str(&format!(
            "  position (m)        x {:.6}  y {:.6}  z {:.6}\n",
            clean(self.position[0]),
            clean(self.position[1]),
            clean(self.position[2])
        ));
        s.push_str(&format!(
            "  roll-pitch-yaw ({unit}) {:.6}  {:.6}  {:.6}\n",
            clean(self.rpy[0]),
            clean(self.rpy[1]),
            clean(self.rpy[2])
        ));
        let q = self.quaternion_wxyz;
        s.push_str(&format!(
            "  quaternion (w x y z) {:.6}  {:.6}  {:.6}  {:.6}\n",
            clean(q[0]),
            clean(q[1]),
            clean(q[2]),
            clean(q[3])
        ));
        s.push_str(&format!(
            "  axis-angle          axis [{:.6}, {:.6}, {:.6}]  angle {:.6} {unit}\n",
            clean(self.axis[0]),
            clean(self.axis[1]),
            clean(self.axis[2]),
            clean(self.angle)
        ));
        s
    }
}

/// Rounds values that print as −0.000000 to 0 for tables (JSON keeps full precision).
pub fn clean(v: f64) -> f64 {
    if v.abs() < 5e-13 {
        0.0
    } else {
        v
    }
}

/// A transform as row-major nested lists.
pub fn rows(t: &Transform) -> [[f64; 4]; 4] {
    t.to_rows()
}

/// Formats an optional limit.
pub fn opt(v: Option<f64>) -> String {
    v.map_or("-".to_string(), |v| format!("{v}"))
}

/// Prints a JSON value on one line.
pub fn print_json(v: &Value) -> Result<(), crate::CliError> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    serde_json::to_writer(&mut out, v).map_err(|e| crate::CliError::Output(e.to_string()))?;
    writeln!(out)?;
    Ok(())
}

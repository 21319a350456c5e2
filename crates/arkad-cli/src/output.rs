//! Formatting shared by the commands: poses as matrix, position, RPY, quaternion, axis-angle;
//! and the up-front check of the files and folders they write.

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

use std::path::Path;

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

/// Checks, before any work, that the output file `path` given with `flag` can be written: a
/// missing folder, a directory, or a place without write permission is bad input (exit 2,
/// naming the flag and the path). The file is left as it was: an existing one keeps its
/// contents (it is opened to append nothing), a new one is removed again. A failure while
/// writing afterwards (a full disk) stays an output error (exit 1).
pub fn check_output_file(flag: &str, path: &Path) -> Result<(), crate::CliError> {
    let fail = |why: String| crate::CliError::Input(format!("{flag} {}: {why}", path.display()));
    if path.is_dir() {
        return Err(fail("is a directory, not a file".into()));
    }
    let existed = path.symlink_metadata().is_ok();
    std::fs::OpenOptions::new()
        .append(true)
        .create(true)
        .open(path)
        .map_err(|e| fail(format!("cannot write this file: {e}")))?;
    if !existed {
        let _ = std::fs::remove_file(path);
    }
    Ok(())
}

/// [`check_output_file`] for each path given.
pub fn check_output_files<'a>(
    files: impl IntoIterator<Item = (&'a str, Option<&'a Path>)>,
) -> Result<(), crate::CliError> {
    files
        .into_iter()
        .filter_map(|(flag, path)| path.map(|p| (flag, p)))
        .try_for_each(|(flag, path)| check_output_file(flag, path))
}

/// Checks, before any work, that files can be written into the output folder `dir` given
/// with `flag`, creating it if missing: bad input (exit 2) otherwise, naming both.
pub fn check_output_dir(flag: &str, dir: &Path) -> Result<(), crate::CliError> {
    let fail = |e: std::io::Error| {
        crate::CliError::Input(format!(
            "{flag} {}: cannot write files into this folder: {e}",
            dir.display()
        ))
    };
    std::fs::create_dir_all(dir).map_err(fail)?;
    let probe = dir.join(format!(".arkad-write-check-{}", std::process::id()));
    std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
        .map_err(fail)?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

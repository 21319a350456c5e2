//! Named frames attached to bodies.

use crate::spatial::Transform;

/// A named frame fixed to a body (or to the world).
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Unique name (a URDF link name, `link3` for DH frame 3, …).
    pub name: String,
    /// The joint whose body carries the frame; `None` for frames fixed in the world.
    pub parent: Option<usize>,
    /// Placement of the frame in that joint's frame (or in the world).
    pub joint_from_frame: Transform,
    /// The frame this one hangs from in the description (a URDF link's parent link, DH frame
    /// i − 1), used to tell the leaves of the tree; `None` for the root and for frames
    /// hanging from nothing named.
    pub parent_frame: Option<usize>,
}

impl Frame {
    /// A frame on the body of `parent` (or the world), placed at `joint_from_frame`.
    pub fn new(
        name: impl Into<String>,
        parent: Option<usize>,
        joint_from_frame: Transform,
    ) -> Self {
        Self {
            name: name.into(),
            parent,
            joint_from_frame,
            parent_frame: None,
        }
    }
}

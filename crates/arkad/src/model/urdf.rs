//! URDF robot descriptions.

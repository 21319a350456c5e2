//! One module per command.

pub mod bench;
pub mod eval;
pub mod fk;
pub mod info;
pub mod robots;

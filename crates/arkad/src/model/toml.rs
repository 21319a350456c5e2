//! TOML robot descriptions.

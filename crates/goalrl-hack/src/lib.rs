//! The workspace-hack crate: no code; its dependencies (Cargo.toml) give the workspace's builds
//! one feature set for the crates they share, so that they share the compiled crates too.

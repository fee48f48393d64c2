//! One module per subcommand: its flags (clap) and the function that runs it.

pub mod allgoal;
pub mod arena;
pub mod bench;
pub mod goals;
pub mod replay;
pub mod rules;
pub mod run;
pub mod sim;
pub mod sweep;

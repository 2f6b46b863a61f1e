//! One module per subcommand.
pub mod materials;

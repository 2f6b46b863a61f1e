//! One module per subcommand.
pub mod design;
pub mod materials;

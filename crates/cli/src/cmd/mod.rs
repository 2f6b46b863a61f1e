//! One module per subcommand.
pub mod design;
pub mod inspect;
pub mod materials;
pub mod shear;

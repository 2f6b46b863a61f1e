//! One module per subcommand.
pub mod design;
pub mod inflate;
pub mod inspect;
pub mod materials;
pub mod shear;

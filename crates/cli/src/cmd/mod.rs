//! One module per subcommand.
pub mod cleft_test;
pub mod design;
pub mod design_load;
pub mod inflate;
pub mod inspect;
pub mod materials;
pub mod relaxation;
pub mod shear;

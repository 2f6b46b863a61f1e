//! `--relaxation kinetic-damping|fire|lbfgs`: the relaxation algorithm of every quasi-static step,
//! shared by `cleft inflate` and `cleft cleft-test`.

use clap::ValueEnum;
use cleft_core::Relaxation;

/// Relaxation algorithm of the quasi-static steps (clap spells the values in kebab case, the
/// names of [`Relaxation::name`]).
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum RelaxationArg {
    /// Dynamic relaxation with kinetic damping (default: every figure in the docs unless
    /// labelled otherwise).
    KineticDamping,
    /// FIRE (Bitzek et al. 2006) on the same fictitious masses, with its published parameters.
    Fire,
    /// Preconditioned L-BFGS on the total potential (line search on the residual's slope).
    Lbfgs,
}

impl RelaxationArg {
    /// The core's algorithm.
    pub fn algorithm(self) -> Relaxation {
        match self {
            RelaxationArg::KineticDamping => Relaxation::KineticDamping,
            RelaxationArg::Fire => Relaxation::Fire,
            RelaxationArg::Lbfgs => Relaxation::Lbfgs,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::RelaxationArg;
    use clap::ValueEnum;

    #[test]
    fn flag_values_are_the_core_names() {
        for a in RelaxationArg::value_variants() {
            let flag = a.to_possible_value().unwrap();
            assert_eq!(flag.get_name(), a.algorithm().name());
        }
        assert_eq!(
            RelaxationArg::value_variants().len(),
            cleft_core::Relaxation::ALL.len()
        );
    }
}

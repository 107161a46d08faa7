//! The command line's subcommands that own their arguments, paths and files; each calls a study
//! of the library (`flexarm_cosim::truth::study`, ...) and writes what it returns.

pub mod compare;
pub mod robust;
pub mod sweep;
pub mod truth;

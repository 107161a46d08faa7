//! The command line's subcommands, each owning its arguments, paths and files: the studies'
//! (`compare`, `truth`, `robust`, `sweep`) call a function of the library
//! (`flexarm_cosim::truth::study`, ...) and write what it returns; `simulate` runs a system, and
//! the helpers `pulse`, `loop` (`in_process`) and `tune` are commands only.

pub mod compare;
pub mod in_process;
pub mod pulse;
pub mod robust;
pub mod simulate;
pub mod sweep;
pub mod truth;
pub mod tune;

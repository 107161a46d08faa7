//! The FMI 2.0 Co-Simulation conformance suite (FMI 2.0.4 chapters 2 and 4; docs/fmi.md).
//!
//! Every check takes a [`Target`]: an FMU's entry points and its generated variable table.
//! What to probe is read from the table (the first Real input, a fixed parameter, a tunable
//! one, an output, a calculated parameter, a bounded variable), so the suite is model-agnostic.
//! `conformance_tests!(target())` expands to one `#[test]` per check, so an FMU crate runs the
//! whole suite with one line and a failure names the check.

pub(crate) use super::harness::*;
pub(crate) use fmi_slave::description::{
    Causality, Fmi2Type, ModelDescription, Start, Variability, Variable,
};
pub(crate) use fmi_slave::sys::*;
pub(crate) use std::ffi::CString;

mod dependencies;
mod fmu_state;
mod fuzz;
mod lifecycle;
mod logging;
mod state_table;
mod stepping;
mod values;

pub use dependencies::*;
pub use fmu_state::*;
pub(crate) use fuzz::value as fuzz_value;
pub use fuzz::*;
pub use lifecycle::*;
pub use logging::*;
pub use state_table::*;
pub use stepping::*;
pub use values::*;

/// The FMU under test.
#[derive(Clone, Copy)]
pub struct Target {
    /// The FMU's entry points.
    pub api: Fmi2Api,
    /// Its variable table.
    pub description: ModelDescription,
    /// Communication step used by the checks (s).
    pub step: f64,
    /// For an FMU that needs a peer to run (RigProxy: a DCP slave): run on every instance the
    /// suite makes, after fmi2Instantiate and after every fmi2Reset.
    pub prepare: Option<Prepare>,
}

impl Target {
    /// The target of an FMU that needs nothing but its entry points.
    pub fn new(api: Fmi2Api, description: ModelDescription, step: f64) -> Target {
        Target {
            api,
            description,
            step,
            prepare: None,
        }
    }

    /// A new instance named `name`, prepared as the target says.
    pub fn instance(&self, name: &str) -> Instance {
        let s = Instance::new(self.api, name, self.description.guid);
        match self.prepare {
            Some(p) => s.prepared_with(p),
            None => s,
        }
    }

    /// Whether the FMU declares the FMU state functions (canGetAndSetFMUstate).
    fn has_fmu_state(&self) -> bool {
        self.description.can_get_and_set_fmu_state
    }

    fn vars(&self) -> impl Iterator<Item = &'static Variable> + '_ {
        self.description.variables.iter()
    }

    fn first(&self, f: impl Fn(&Variable) -> bool) -> Option<&'static Variable> {
        self.vars().find(|v| f(v))
    }

    fn real_inputs(&self) -> Vec<&'static Variable> {
        self.vars()
            .filter(|v| v.ty == Fmi2Type::Real && v.causality == Causality::Input)
            .collect()
    }

    /// Every Real output, for comparing runs.
    fn real_outputs(&self) -> Vec<u32> {
        self.vars()
            .filter(|v| v.ty == Fmi2Type::Real && v.causality == Causality::Output)
            .map(|v| v.vr)
            .collect()
    }

    /// An unused value reference of type `ty`.
    fn unknown_vr(&self, ty: Fmi2Type) -> u32 {
        (1_000_000..)
            .find(|&vr| self.description.variable(ty, vr).is_none())
            .unwrap()
    }

    /// Sets every Real input to a small, deterministic stimulus around its start value
    /// (inside its min/max), different for each `seed`.
    pub fn stimulate(&self, s: &Instance, k: usize, seed: usize) {
        let t = k as f64 * self.step;
        for (i, v) in self.real_inputs().into_iter().enumerate() {
            let start = match v.start {
                Start::Real(x) => x,
                _ => 0.0,
            };
            let amp = 0.01 * (1 + seed) as f64;
            let mut x = start + amp * ((1.0 + 0.37 * i as f64) * 5.0 * t).sin();
            if let Some(min) = v.min {
                x = x.max(min);
            }
            if let Some(max) = v.max {
                x = x.min(max);
            }
            assert_eq!(s.set_real(v.vr, x), OK, "{}", s.log.dump());
        }
    }

    /// Steps `from..to` with the stimulus, asserting each step succeeds (OK or Warning).
    pub fn run_steps(&self, s: &Instance, from: usize, to: usize, seed: usize) {
        for k in from..to {
            self.stimulate(s, k, seed);
            let st = s.do_step(k as f64 * self.step, self.step);
            assert!(
                st == OK || st == WARNING,
                "step {k}: {st}\n{}",
                s.log.dump()
            );
        }
    }
}

/// One `#[test]` per check of the suite for `$target` (an expression of type [`Target`]).
#[macro_export]
macro_rules! conformance_tests {
    ($target:expr) => {
        $crate::conformance_tests!(@each $target;
            version_and_platform instantiate_rejects_bad_arguments null_pointers_are_errors
            unknown_value_references_are_named non_finite_values_are_rejected
            causality_and_variability_decide_what_is_settable values_outside_min_max_are_rejected
            communication_point_and_step_size_are_checked
            setup_experiment_arguments_are_checked state_table
            unsupported_capabilities_answer_error set_debug_logging
            fmu_state_round_trips_bit_for_bit corrupt_foreign_and_future_states_are_refused
            fmu_state_handles_an_importer_gets_wrong_are_refused
            reset_returns_to_start_values threads_equal_serial_runs
            initial_unknowns_declare_their_dependencies
            states_from_every_state_restore_by_set_and_by_deserialize
            random_call_sequences_end_in_defined_states);
    };
    (@each $target:expr; $($check:ident)*) => {
        $(
            #[test]
            fn $check() {
                $crate::suite::$check(&$target);
            }
        )*
    };
}

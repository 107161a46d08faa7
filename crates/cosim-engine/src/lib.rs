//! A co-simulation engine for FMI 2.0 and FMI 3.0 Co-Simulation FMUs, and for models written
//! in Rust beside them. It knows no particular model. The seams follow libcosim's
//! (open-simulation-platform/libcosim):
//!
//! - a [`System`]: components made from a [`Model`] (an [`Fmu`], or a model in Rust such as the
//!   bundled [`Signal`]), connections and parameters, every one checked; read from SSP 1.0
//!   ([`System::open`]) or built in code ([`SystemBuilder`]), the SSP reader building through
//!   the same API;
//! - typed variable handles resolved once ([`System::var`], [`Var`]): `f64`, `i32`, `bool`,
//!   `String`, read and set without string work;
//! - an [`Execution`]: owns (an `Arc` of) its system and is `Send`; instantiates the slaves,
//!   sets start values, initialises in dependency order, steps by hand ([`Execution::step`])
//!   or to a time ([`Execution::simulate_until`]), terminates, or resets and runs again;
//! - a [`Slave`]: one running instance, the trait the FMU instances and models in Rust
//!   implement, so that algorithms and observers know no FMI;
//! - an [`Algorithm`]: how the slaves get from one communication point to the next
//!   ([`AlgorithmKind`]: `propagating`, `jacobi`, `gauss-seidel`; or one of the program's);
//! - [`Manipulator`]s that change a run at its communication points ([`Scenario`]: scheduled
//!   and conditional sets) and [`Observer`]s that watch it through a read-only [`View`]: the
//!   [`Recorder`] (CSV, Parquet or memory), [`StepTimes`], real-time [`Pacing`], [`Progress`].
//!
//! Every FMU instance is made with its own message sink (the `fmi-import` crate), so an
//! execution's messages are its own ([`Execution::take_messages`]) without the engine
//! installing any logger: a program keeps its own, and may have the messages passed on to it
//! ([`Forward::Log`]). [`run()`] is a whole run in one call, as a command line makes it.
//! Errors are one [`Error`] whose kind a caller can match and whose text names the file, line,
//! component, variable or function at fault.
//!
//! ```no_run
//! use cosim_engine::{Execution, Output, Recorder, Scenario, System};
//!
//! # fn main() -> cosim_engine::Result<()> {
//! let system = System::open("target/ssp/ifntsmc2.ssp".as_ref())?;
//! let theta2 = system.var::<f64>("plant.theta2")?;
//! let yd2 = system.var::<f64>("controller.yd2")?;
//! let recorded = ["plant.theta1".to_string(), "plant.theta2".to_string()];
//! let recorder = Recorder::new(&system, &Output::Memory, Some(&recorded))?;
//! let mut exec = Execution::new(system, 0.002)?;
//! let rec = exec.add_observer(recorder);
//! exec.add_manipulator(Scenario::new().at(1.0, &yd2, 0.8)?);
//! exec.initialize()?;
//! for _ in 0..1000 {
//!     exec.step()?;
//! }
//! println!("theta2(2 s) = {}", exec.get(&theta2)?);
//! exec.terminate()?;
//! let table = exec.remove_observer::<Recorder>(rec).and_then(Recorder::into_table);
//! # Ok(())
//! # }
//! ```

#![deny(missing_docs)]
#![forbid(unsafe_code)]

mod algorithm;
mod builder;
mod cache;
mod description;
mod error;
mod execution;
mod fmu;
mod instances;
pub mod limits;
mod manipulator;
mod messages;
mod model;
mod observer;
pub mod plan;
mod recorder;
mod run;
mod signal;
mod slave;
pub mod ssp;
mod system;
mod value;
mod variable;
mod view;

pub use algorithm::{Algorithm, AlgorithmKind, FixedStep, GaussSeidel};
pub use builder::SystemBuilder;
pub use description::{ArrayElement, FmiIdentity, FmiVersion, ModelDescription, VarType, Variable};
pub use error::{Error, Result};
pub use execution::{Ended, Execution, ManipulatorId, ObserverId};
pub use fmu::Fmu;
pub use instances::Instances;
pub use manipulator::{Manipulator, ManipulatorResult, Scenario};
pub use messages::{FIRST_FEW, Forward, MAX_MESSAGES, Message, MessageLog, Messages, log_path};
pub use model::Model;
pub use model_description::Causality;
pub use observer::{
    Observer, ObserverResult, Pacing, Point, Progress, RunStart, STEP_TIME_BUCKETS, StepDone,
    StepTimes,
};
pub use recorder::{
    MAX_MEMORY_VALUES, Output, ROW_GROUP_ROWS, Recorder, Table, is_parquet, parquet_properties,
};
pub use run::{RunOptions, RunReport, run, run_on};
pub use signal::Signal;
pub use slave::{Function, Slave, SlaveResult};
pub use system::{Component, Experiment, LOAD_THREADS, Link, Parameter, System};
pub use value::{Value, Values, from_hex, to_hex};
pub use variable::{Kind, Var};
pub use view::{View, Writer};

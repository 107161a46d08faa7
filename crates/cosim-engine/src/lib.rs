//! A co-simulation engine for FMI 2.0 Co-Simulation FMUs assembled in SSP 1.0 systems. It
//! knows no particular model: it reads a system, loads its FMUs, checks every connector,
//! connection and parameter against them, and runs it.
//!
//! Three seams, after libcosim's (open-simulation-platform/libcosim):
//!
//! - an [`Execution`]: the instances of a system's FMUs, initialised in dependency order,
//!   stepped by hand ([`Execution::step`]) or to a time ([`Execution::simulate_until`]),
//!   terminated, or reset and run again on the same instances;
//! - an [`Algorithm`]: how the FMUs get from one communication point to the next
//!   ([`AlgorithmKind`]: `propagating`, `jacobi`, `gauss-seidel`);
//! - [`Observer`]s, several at once: the [`Recorder`] (CSV, Parquet or memory), the step-time
//!   statistics ([`StepTimes`]), real-time [`Pacing`], a [`Progress`] bar.
//!
//! The FMUs' messages are kept per execution ([`Execution::take_messages`]), so two executions
//! on two threads keep them apart. [`run()`] is the whole run in one call, as the command
//! line makes it. Errors are an [`Error`] whose kind a caller can match.
//!
//! ```no_run
//! use cosim_engine::{Execution, Output, Recorder, System};
//!
//! # fn main() -> cosim_engine::Result<()> {
//! let system = System::open("target/ssp/ifntsmc2.ssp".as_ref())?;
//! let mut exec = Execution::new(system, 0.002)?;
//! let theta = ["plant.theta1".to_string(), "plant.theta2".to_string()];
//! let rec = exec.add_observer(Recorder::new(exec.system(), &Output::Memory, Some(&theta))?);
//! exec.initialize()?;
//! for _ in 0..500 {
//!     exec.step()?;
//! }
//! println!("theta2(1 s) = {}", exec.value("plant.theta2")?);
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
mod parallel;
mod recorder;
mod run;
mod signal;
mod slave;
pub mod ssp;
mod system;
mod variable;
mod view;

pub use algorithm::{Algorithm, AlgorithmKind, FixedStep, GaussSeidel};
pub use builder::SystemBuilder;
pub use description::{FmiIdentity, FmiVersion, ModelDescription, VarType, Variable};
pub use error::{Error, Result};
pub use execution::{Execution, ManipulatorId, ObserverId};
pub use fmu::Fmu;
pub use instances::Instances;
pub use manipulator::{Manipulator, ManipulatorResult, Scenario};
pub use messages::{FIRST_FEW, Forward, MAX_MESSAGES, Message, MessageLog, Messages, log_path};
pub use model::Model;
pub use observer::{
    Observer, ObserverResult, Pacing, Point, Progress, RunStart, STEP_TIME_BUCKETS, StepDone,
    StepTimes,
};
pub use parallel::par_map;
pub use recorder::{
    MAX_MEMORY_VALUES, Output, ROW_GROUP_ROWS, Recorder, Table, is_parquet, parquet_properties,
};
pub use run::{RunOptions, RunReport, run, run_on};
pub use signal::Signal;
pub use slave::{Function, Slave, SlaveResult};
pub use ssp::Value;
pub use system::{Component, Experiment, LOAD_THREADS, Link, Parameter, System};
pub use variable::{Kind, Var};
pub use view::{View, Writer};

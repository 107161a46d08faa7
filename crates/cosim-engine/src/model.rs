//! What a component is made from: a [`Model`] describes its variables and makes instances
//! ([`Slave`]s) of itself. An FMU is one (`Fmu`); a model written in Rust is another, added to
//! a system in code (`SystemBuilder::add_model`), so that a test double, a signal source, a
//! model in Rust or a remote slave takes part in a run like an FMU.

use crate::Result;
use crate::description::ModelDescription;
use crate::fmu::Fmu;
use crate::messages::MessageLog;
use crate::slave::Slave;

/// A model: its description, and instances of it (module documentation). Shared by the
/// executions of a system, on any thread.
pub trait Model: Send + Sync {
    /// The variables, their causalities, types and units, and the feedthrough graph.
    fn description(&self) -> &ModelDescription;

    /// A new instance for the component `name`; what it logs goes to `log` (the execution's
    /// messages).
    fn instantiate(&self, name: &str, log: &MessageLog) -> Result<Box<dyn Slave>>;

    /// Where the model comes from, for errors: an .fmu's path, or a name.
    fn source(&self) -> String;
}

impl Model for Fmu {
    fn description(&self) -> &ModelDescription {
        &self.description
    }

    fn instantiate(&self, name: &str, log: &MessageLog) -> Result<Box<dyn Slave>> {
        Fmu::instantiate(self, name, log).map(|s| Box::new(s) as Box<dyn Slave>)
    }

    fn source(&self) -> String {
        self.path.display().to_string()
    }
}

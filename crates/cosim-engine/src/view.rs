//! What observers and manipulators get of the slaves: a [`View`] reads (by handle, or a batch of
//! value references of one component, as a recorder does) and can change nothing; a
//! [`Writer`] (a manipulator's) also sets, by handle, what the next step starts from. Neither
//! can step a slave or run a Common call: the execution keeps the run's order.

use crate::description::VarType;
use crate::instances::Instances;
use crate::value::{Value, Values};
use crate::variable::{Kind, Var};
use crate::{Error, Result};

/// A read-only view of an execution's slaves (module documentation).
pub struct View<'a, 'b> {
    pub(crate) fmus: &'a mut Instances<'b>,
    pub(crate) system: u64,
}

impl View<'_, '_> {
    /// How many components.
    pub fn len(&self) -> usize {
        self.fmus.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.fmus.is_empty()
    }

    /// The name of component `c`.
    pub fn name(&self, c: usize) -> &str {
        self.fmus.name(c)
    }

    /// The value of `var` (a handle from `System::var`).
    pub fn get<T: Kind>(&mut self, var: &Var<T>) -> Result<T> {
        var.check(self.system)?;
        T::get(self.fmus, var.component, var.vr).map_err(|e| e.context(var.name()))
    }

    /// The Reals of `vrs` of component `c` into `out` (same length), in one call; a value the
    /// exchange has just read is not read again.
    pub fn get_real(&mut self, c: usize, vrs: &[u32], out: &mut [f64]) -> Result<()> {
        self.fmus.get_real(c, vrs, out)
    }

    /// The Integers of `vrs` of component `c` into `out`.
    pub fn get_integer(&mut self, c: usize, vrs: &[u32], out: &mut [i32]) -> Result<()> {
        self.fmus.get_integer(c, vrs, out)
    }

    /// The Booleans of `vrs` of component `c` into `out`.
    pub fn get_boolean(&mut self, c: usize, vrs: &[u32], out: &mut [bool]) -> Result<()> {
        self.fmus.get_boolean(c, vrs, out)
    }

    /// The Strings of `vrs` of component `c`.
    pub fn get_string(&mut self, c: usize, vrs: &[u32]) -> Result<Vec<String>> {
        self.fmus.get_string(c, vrs)
    }

    /// The values of `vrs` of component `c`, of a type FMI 3.0 adds (`out`'s), into `out`.
    pub fn get_values(&mut self, c: usize, vrs: &[u32], out: &mut Values) -> Result<()> {
        self.fmus.get_values(c, vrs, out)
    }

    /// The value of variable `vr` of type `ty` of component `c`, whatever its type.
    pub fn value(&mut self, c: usize, vr: u32, ty: VarType) -> Result<Value> {
        self.fmus.value(c, vr, ty)
    }
}

/// A manipulator's access: reads like a [`View`], and sets parameters and inputs that no
/// connection feeds (a connection would overwrite the value at the next exchange, so setting
/// a connected input is refused, naming the connection).
pub struct Writer<'a, 'b> {
    pub(crate) view: View<'a, 'b>,
    /// The links, to refuse setting an input one of them feeds.
    pub(crate) links: &'a [crate::Link],
    /// Whether anything was set (the execution then exchanges again).
    pub(crate) changed: bool,
}

impl<'a, 'b> std::ops::Deref for Writer<'a, 'b> {
    type Target = View<'a, 'b>;
    fn deref(&self) -> &Self::Target {
        &self.view
    }
}

impl std::ops::DerefMut for Writer<'_, '_> {
    fn deref_mut(&mut self) -> &mut Self::Target {
        &mut self.view
    }
}

impl Writer<'_, '_> {
    /// Sets `var` (a parameter the model lets change while running, or an input no connection
    /// feeds) for the step from this point on.
    pub fn set<T: Kind>(&mut self, var: &Var<T>, value: T) -> Result<()> {
        var.check(self.view.system)?;
        if let Some(l) = self
            .links
            .iter()
            .find(|l| l.to == (var.component, var.vr) && l.ty == T::TYPE)
        {
            return Err(Error::Variable(format!(
                "{}: fed by the connection {}, which sets it at every exchange; set the source, \
                 or an input no connection feeds",
                var.name(),
                l.label
            )));
        }
        self.changed = true;
        T::set(self.view.fmus, var.component, var.vr, &value).map_err(|e| e.context(var.name()))
    }
}

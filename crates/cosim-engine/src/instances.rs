//! The slaves of an execution as algorithms see them: get, set and step by component index,
//! each failure an `Error::Fmu` naming the component and the function.

use crate::cache::ValueCache;
use crate::description::VarType;
use crate::slave::{Function, Slave};
use crate::value::{Value, Values};

use crate::system::Component;
use crate::{Error, Result};

/// The instances of an execution's components, indexed as `System::components`.
pub struct Instances<'a> {
    pub(crate) inner: &'a mut [Box<dyn Slave>],
    pub(crate) components: &'a [Component],
    /// The Real values read at the current communication point (cache.rs).
    pub(crate) cache: &'a mut ValueCache,
}

impl Instances<'_> {
    /// How many components.
    pub fn len(&self) -> usize {
        self.inner.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.inner.is_empty()
    }

    /// The name of component `c`.
    pub fn name(&self, c: usize) -> &str {
        &self.components[c].name
    }

    fn failed(&self, c: usize, function: Function, e: impl std::fmt::Display) -> Error {
        failed(self.components, c, self.inner[c].function_name(function), e)
    }

    /// fmi2GetReal of `vrs` into `out` (same length). A value already read at this
    /// communication point, and not changed since by a step or a set, is not read again.
    pub fn get_real(&mut self, c: usize, vrs: &[u32], out: &mut [f64]) -> Result<()> {
        let Instances {
            inner,
            components,
            cache,
        } = self;
        cache.get(c, vrs, out, |v, o| match inner[c].get_real(v, o) {
            Ok(_) => Ok(()),
            Err(e) => Err(failed(
                components,
                c,
                inner[c].function_name(Function::GetReal),
                e,
            )),
        })
    }

    /// fmi2GetInteger of `vrs` into `out`.
    pub fn get_integer(&mut self, c: usize, vrs: &[u32], out: &mut [i32]) -> Result<()> {
        match self.inner[c].get_integer(vrs, out) {
            Ok(_) => Ok(()),
            Err(e) => Err(self.failed(c, Function::GetInteger, e)),
        }
    }

    /// fmi2GetBoolean of `vrs` into `out`.
    pub fn get_boolean(&mut self, c: usize, vrs: &[u32], out: &mut [bool]) -> Result<()> {
        match self.inner[c].get_boolean(vrs, out) {
            Ok(_) => Ok(()),
            Err(e) => Err(self.failed(c, Function::GetBoolean, e)),
        }
    }

    /// fmi2GetString of `vrs`.
    pub fn get_string(&mut self, c: usize, vrs: &[u32]) -> Result<Vec<String>> {
        self.inner[c]
            .get_string(vrs)
            .map_err(|e| self.failed(c, Function::GetString, e))
    }

    /// fmi2SetReal.
    pub fn set_real(&mut self, c: usize, vrs: &[u32], values: &[f64]) -> Result<()> {
        match self.inner[c].set_real(vrs, values) {
            Ok(_) => {
                self.cache.after_set_real(c, vrs);
                Ok(())
            }
            Err(e) => {
                self.cache.forget(c);
                Err(self.failed(c, Function::SetReal, e))
            }
        }
    }

    /// fmi2SetInteger.
    pub fn set_integer(&mut self, c: usize, vrs: &[u32], values: &[i32]) -> Result<()> {
        self.cache.forget(c);
        match self.inner[c].set_integer(vrs, values) {
            Ok(_) => Ok(()),
            Err(e) => Err(self.failed(c, Function::SetInteger, e)),
        }
    }

    /// fmi2SetBoolean.
    pub fn set_boolean(&mut self, c: usize, vrs: &[u32], values: &[bool]) -> Result<()> {
        self.cache.forget(c);
        match self.inner[c].set_boolean(vrs, values) {
            Ok(_) => Ok(()),
            Err(e) => Err(self.failed(c, Function::SetBoolean, e)),
        }
    }

    /// fmi2SetString of one variable; a text holding a NUL byte is refused.
    pub fn set_string(&mut self, c: usize, vr: u32, text: &str) -> Result<()> {
        self.set_strings(c, &[vr], &[text])
    }

    /// fmi2SetString of `vrs`; a text holding a NUL byte is refused.
    pub fn set_strings(&mut self, c: usize, vrs: &[u32], values: &[&str]) -> Result<()> {
        for (&vr, text) in vrs.iter().zip(values) {
            if text.contains('\0') {
                return Err(Error::Variable(format!(
                    "{}: a String value for value reference {vr} holds a NUL byte",
                    self.components[c].name
                )));
            }
        }
        self.cache.forget(c);
        match self.inner[c].set_string(vrs, values) {
            Ok(_) => Ok(()),
            Err(e) => Err(self.failed(c, Function::SetString, e)),
        }
    }

    /// The values of `vrs`, of a type FMI 3.0 adds (`out`'s), into `out`, resized to
    /// `vrs.len()`.
    pub fn get_values(&mut self, c: usize, vrs: &[u32], out: &mut Values) -> Result<()> {
        out.resize(vrs.len());
        let ty = out.ty();
        match self.inner[c].get_values(vrs, out) {
            Ok(_) if out.len() == vrs.len() => Ok(()),
            Ok(_) => Err(self.failed(
                c,
                Function::GetValues(ty),
                format!("{} values for {} value references", out.len(), vrs.len()),
            )),
            Err(e) => Err(self.failed(c, Function::GetValues(ty), e)),
        }
    }

    /// Sets the values of `vrs`, of a type FMI 3.0 adds.
    pub fn set_values(&mut self, c: usize, vrs: &[u32], values: &Values) -> Result<()> {
        self.cache.forget(c);
        match self.inner[c].set_values(vrs, values) {
            Ok(_) => Ok(()),
            Err(e) => Err(self.failed(c, Function::SetValues(values.ty()), e)),
        }
    }

    /// The value of the variable `vr` of type `ty` of component `c`, whatever its type.
    pub fn value(&mut self, c: usize, vr: u32, ty: VarType) -> Result<Value> {
        Ok(match ty {
            VarType::Real => {
                let mut x = [0.0];
                self.get_real(c, &[vr], &mut x)?;
                Value::Real(x[0])
            }
            VarType::Integer => {
                let mut x = [0];
                self.get_integer(c, &[vr], &mut x)?;
                Value::Integer(x[0])
            }
            VarType::Boolean => {
                let mut x = [false];
                self.get_boolean(c, &[vr], &mut x)?;
                Value::Boolean(x[0])
            }
            VarType::String => Value::String(self.get_string(c, &[vr])?.pop().unwrap_or_default()),
            other => {
                let mut v = Values::zeros(other, 1).expect("a type FMI 3.0 adds");
                self.get_values(c, &[vr], &mut v)?;
                v.get(0).expect("one value, checked by get_values")
            }
        })
    }

    /// Sets the variable `vr` of component `c` to `value` (of the variable's type).
    pub fn set(&mut self, c: usize, vr: u32, value: &Value) -> Result<()> {
        match value {
            Value::Real(x) => self.set_real(c, &[vr], &[*x]),
            Value::Integer(x) => self.set_integer(c, &[vr], &[*x]),
            Value::Boolean(x) => self.set_boolean(c, &[vr], &[*x]),
            Value::String(text) => self.set_string(c, vr, text),
            other => {
                let v = Values::of(other).expect("a type FMI 3.0 adds");
                self.set_values(c, &[vr], &v)
            }
        }
    }

    /// fmi2DoStep of component `c` from `t` by `h` (noSetFMUStatePriorToCurrentPoint true).
    /// An FMU that returns Error, Discard or Fatal stops the run.
    pub fn do_step(&mut self, c: usize, t: f64, h: f64) -> Result<()> {
        self.cache.forget(c);
        match self.inner[c].do_step(t, h) {
            Ok(_) => Ok(()),
            Err(e) => Err(Error::Fmu {
                component: self.components[c].name.clone(),
                function: self.inner[c].function_name(Function::DoStep),
                at: format!(" at t = {t}"),
                message: format!("{e}; the run stopped, the results up to t = {t} are written"),
            }),
        }
    }

    /// Component `c`'s instance for a Common call (initialisation, terminate, reset), after
    /// which none of its values read before is trusted.
    pub(crate) fn common(&mut self, c: usize) -> &mut dyn Slave {
        self.cache.forget(c);
        &mut *self.inner[c]
    }
}

fn failed(
    components: &[Component],
    c: usize,
    function: &'static str,
    e: impl std::fmt::Display,
) -> Error {
    Error::Fmu {
        component: components[c].name.clone(),
        function,
        at: String::new(),
        message: e.to_string(),
    }
}

/// Calls one of the Common functions on every instance, naming the first that fails (by the
/// function's name in that instance's FMI version).
pub(crate) fn each(
    fmus: &mut Instances<'_>,
    function: Function,
    hint: &str,
    mut call: impl FnMut(&mut dyn Slave) -> std::result::Result<(), String>,
) -> Result<()> {
    for c in 0..fmus.len() {
        let slave = fmus.common(c);
        let name = slave.function_name(function);
        if let Err(e) = call(slave) {
            return Err(Error::Fmu {
                component: fmus.name(c).to_string(),
                function: name,
                at: String::new(),
                message: format!("{e}{hint}"),
            });
        }
    }
    Ok(())
}

/// The Common calls as closures for `each`.
pub(crate) mod calls {
    use super::*;

    pub(crate) fn setup_experiment(
        start: f64,
    ) -> impl FnMut(&mut dyn Slave) -> std::result::Result<(), String> {
        move |i| i.setup_experiment(start)
    }

    pub(crate) fn enter_initialization_mode(i: &mut dyn Slave) -> std::result::Result<(), String> {
        i.enter_initialization_mode()
    }

    pub(crate) fn exit_initialization_mode(i: &mut dyn Slave) -> std::result::Result<(), String> {
        i.exit_initialization_mode()
    }

    pub(crate) fn terminate(i: &mut dyn Slave) -> std::result::Result<(), String> {
        i.terminate()
    }

    pub(crate) fn reset(i: &mut dyn Slave) -> std::result::Result<(), String> {
        i.reset()
    }
}

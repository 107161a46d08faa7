//! `cosim_engine._cosim_engine`, the extension module of the Python package `cosim_engine`:
//! the engine's API (crates/cosim-engine) from Python, with pyo3. Nothing here decides what a
//! run is: `simulate` opens and plans a run as the command line does (`cosim_engine::plan`),
//! and `System`, `Execution` and `Var` wrap the engine's types of those names. The engine runs
//! with the GIL released, so Python threads run executions side by side. Errors are
//! exceptions of the engine's kinds (`cosim_engine.Error` and one subclass per kind) with the
//! engine's message. The stubs in python/cosim_engine/_cosim_engine.pyi document the same API
//! for editors.

use cosim_engine as engine;
use engine::{
    Execution as EngineExecution, Output, Recorder, System as EngineSystem, Value, VarType,
};
use numpy::{PyArray1, PyArrayMethods as _};
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

create_exception!(
    cosim_engine,
    Error,
    PyException,
    "An error of the engine; `kind` names its kind."
);
create_exception!(
    cosim_engine,
    SystemError,
    Error,
    "A system description or the system it describes is refused."
);
create_exception!(cosim_engine, LoadError, Error, "An FMU cannot be loaded.");
create_exception!(
    cosim_engine,
    VariableError,
    Error,
    "A variable does not exist, has another type or causality, or a value does not parse as its type."
);
create_exception!(
    cosim_engine,
    FmuError,
    Error,
    "A slave's call failed (an FMU function returned Error, Discard or Fatal)."
);
create_exception!(
    cosim_engine,
    LimitError,
    Error,
    "A bound the engine puts on its input was exceeded."
);
create_exception!(
    cosim_engine,
    StateError,
    Error,
    "The execution was asked something its state does not allow."
);
create_exception!(
    cosim_engine,
    ObserverError,
    Error,
    "An observer or a manipulator failed (a recorder that cannot write)."
);

/// The engine's error as the exception of its kind, with `kind` set.
fn to_py(e: engine::Error) -> PyErr {
    let text = e.to_string();
    let (err, kind) = match e {
        engine::Error::System(_) => (SystemError::new_err(text), "system"),
        engine::Error::Load(_) => (LoadError::new_err(text), "load"),
        engine::Error::Variable(_) => (VariableError::new_err(text), "variable"),
        engine::Error::Fmu { .. } => (FmuError::new_err(text), "fmu"),
        engine::Error::Limit(_) => (LimitError::new_err(text), "limit"),
        engine::Error::State(_) => (StateError::new_err(text), "state"),
        engine::Error::Observer(_) => (ObserverError::new_err(text), "observer"),
        _ => (Error::new_err(text), "other"),
    };
    Python::attach(|py| {
        let _ = err.value(py).setattr("kind", kind);
    });
    err
}

trait OrPy<T> {
    fn or_py(self) -> PyResult<T>;
}

impl<T> OrPy<T> for engine::Result<T> {
    fn or_py(self) -> PyResult<T> {
        self.map_err(to_py)
    }
}

/// A value of the engine as a Python object: float, int, bool, str or bytes.
fn value_to_py(py: Python<'_>, v: Value) -> PyResult<Py<PyAny>> {
    Ok(match v {
        Value::Real(x) => x.into_pyobject(py)?.into_any().unbind(),
        Value::Float32(x) => f64::from(x).into_pyobject(py)?.into_any().unbind(),
        Value::Integer(x) => x.into_pyobject(py)?.into_any().unbind(),
        Value::Int8(x) => x.into_pyobject(py)?.into_any().unbind(),
        Value::UInt8(x) => x.into_pyobject(py)?.into_any().unbind(),
        Value::Int16(x) => x.into_pyobject(py)?.into_any().unbind(),
        Value::UInt16(x) => x.into_pyobject(py)?.into_any().unbind(),
        Value::UInt32(x) => x.into_pyobject(py)?.into_any().unbind(),
        Value::Int64(x) => x.into_pyobject(py)?.into_any().unbind(),
        Value::UInt64(x) => x.into_pyobject(py)?.into_any().unbind(),
        Value::Boolean(x) => x.into_pyobject(py)?.to_owned().into_any().unbind(),
        Value::String(x) => x.into_pyobject(py)?.into_any().unbind(),
        Value::Binary(x) => PyBytes::new(py, &x).into_any().unbind(),
    })
}

/// A Python object as a value of type `ty` (`name` for the error): a float for Real and
/// Float32, an int in the type's range for the integers (a bool is refused there), a bool, a
/// str, bytes; a str for any type is read as the command line reads `--set` (`Value::parse`).
fn py_to_value(name: &str, ty: VarType, obj: &Bound<'_, PyAny>) -> PyResult<Value> {
    let wrong = || {
        VariableError::new_err(format!(
            "{name} is a {} variable; {} is not a value of it",
            ty.name(),
            obj.repr().map(|r| r.to_string()).unwrap_or_default()
        ))
    };
    if ty != VarType::String
        && let Ok(text) = obj.extract::<String>()
    {
        return Value::parse(ty, &text).ok_or_else(wrong);
    }
    let is_bool = obj.is_instance_of::<pyo3::types::PyBool>();
    let int = |obj: &Bound<'_, PyAny>| -> PyResult<i128> {
        if is_bool {
            return Err(wrong());
        }
        obj.extract::<i128>().map_err(|_| wrong())
    };
    let fit = |x: i128| -> PyResult<Value> { Value::parse(ty, &x.to_string()).ok_or_else(wrong) };
    match ty {
        VarType::Real => obj.extract::<f64>().map(Value::Real).map_err(|_| wrong()),
        VarType::Float32 => {
            let x = obj.extract::<f64>().map_err(|_| wrong())?;
            Value::Real(x).to_type(VarType::Float32).ok_or_else(wrong)
        }
        VarType::Boolean if is_bool => Ok(Value::Boolean(obj.extract::<bool>()?)),
        VarType::Boolean => Err(wrong()),
        VarType::String => obj
            .extract::<String>()
            .map(Value::String)
            .map_err(|_| wrong()),
        VarType::Binary => obj
            .extract::<Vec<u8>>()
            .map(Value::Binary)
            .map_err(|_| wrong()),
        _ => fit(int(obj)?),
    }
}

/// A system: its components, connections, parameters and experiment, checked.
#[pyclass(name = "System", module = "cosim_engine", frozen)]
struct PySystem {
    inner: Arc<EngineSystem>,
    /// A lone FMU (`open` of an .fmu): its run takes fmpy's step rule.
    lone_fmu: bool,
}

#[pymethods]
impl PySystem {
    /// Opens a system file: an .fmu (a system of that FMU alone, named after the file), an
    /// .ssp, an .ssd or a folder holding SystemStructure.ssd; `parameters` sets parameters or
    /// inputs' start values by `component.variable` (values as `Execution.set` takes them).
    #[staticmethod]
    #[pyo3(signature = (path, parameters = None, allow_outside_references = false))]
    fn open(
        py: Python<'_>,
        path: PathBuf,
        parameters: Option<&Bound<'_, PyDict>>,
        allow_outside_references: bool,
    ) -> PyResult<Self> {
        let (mut system, lone_fmu) = py
            .detach(|| engine::plan::open_any(&path, allow_outside_references))
            .or_py()?;
        if let Some(p) = parameters {
            for (k, v) in p.iter() {
                let name: String = k.extract()?;
                let text = match system.variable(&name) {
                    Ok((_, var)) => py_to_value(&name, var.ty, &v)?.to_text(),
                    Err(e) => return Err(to_py(e)),
                };
                system
                    .set_parameter_text(&format!("{name}={text}"), "parameters")
                    .or_py()?;
            }
        }
        Ok(PySystem {
            inner: Arc::new(system),
            lone_fmu,
        })
    }

    /// The system's name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// The components' names, in order.
    #[getter]
    fn components(&self) -> Vec<String> {
        self.inner
            .components
            .iter()
            .map(|c| c.name.clone())
            .collect()
    }

    /// Every variable as `component.variable`, with its type and causality:
    /// `{name: (type, causality)}`.
    fn variables(&self) -> Vec<(String, String, String)> {
        let mut out = Vec::new();
        for c in &self.inner.components {
            for v in &c.description().variables {
                out.push((
                    format!("{}.{}", c.name, v.name),
                    v.ty.name().to_string(),
                    v.causality.to_string(),
                ));
            }
        }
        out
    }

    /// The connections, as (from, to) names.
    fn connections(&self) -> Vec<String> {
        self.inner.links.iter().map(|l| l.label.clone()).collect()
    }

    /// (start, stop or None, step or None) of the system's experiment.
    #[getter]
    fn experiment(&self) -> (f64, Option<f64>, Option<f64>) {
        let e = &self.inner.experiment;
        (e.start_time, e.stop_time, e.step_size)
    }

    /// A typed handle of `component.variable`, resolved once.
    fn var(&self, name: &str) -> PyResult<PyVar> {
        PyVar::resolve(&self.inner, name)
    }

    fn __repr__(&self) -> String {
        format!(
            "System({:?}: {} components, {} connections)",
            self.inner.name,
            self.inner.components.len(),
            self.inner.links.len()
        )
    }
}

/// A system built in code, as `SystemBuilder` builds it in Rust: each call checks at once
/// and names what it refuses.
#[pyclass(name = "SystemBuilder", module = "cosim_engine")]
struct PySystemBuilder {
    inner: Option<engine::SystemBuilder>,
}

impl PySystemBuilder {
    fn builder(&mut self) -> PyResult<&mut engine::SystemBuilder> {
        self.inner
            .as_mut()
            .ok_or_else(|| StateError::new_err("this builder has built its system"))
    }
}

#[pymethods]
impl PySystemBuilder {
    #[new]
    fn new(name: &str) -> Self {
        PySystemBuilder {
            inner: Some(engine::SystemBuilder::new(name)),
        }
    }

    /// Adds the FMU at `path` as component `name`.
    fn add_fmu(&mut self, name: &str, path: PathBuf) -> PyResult<()> {
        self.builder()?.add_fmu(name, &path).or_py()?;
        Ok(())
    }

    /// Connects the output `source` to the input `target` (`component.variable`).
    fn connect(&mut self, source: &str, target: &str) -> PyResult<()> {
        self.builder()?.connect(source, target).or_py()?;
        Ok(())
    }

    /// Sets a parameter, or an input's start value.
    fn set_parameter(&mut self, name: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let b = self.builder()?;
        let (comp, var) = name.split_once('.').ok_or_else(|| {
            VariableError::new_err(format!("{name}: expected component.variable"))
        })?;
        let ty = b
            .components()
            .iter()
            .find(|c| c.name == comp)
            .and_then(|c| c.description().variable(var).map(|v| v.ty))
            .ok_or_else(|| VariableError::new_err(format!("no variable {name}")))?;
        let value = py_to_value(name, ty, value)?;
        b.set_parameter(name, value).or_py()?;
        Ok(())
    }

    /// The stop time of the experiment.
    fn stop_time(&mut self, t: f64) -> PyResult<()> {
        self.builder()?.stop_time(t);
        Ok(())
    }

    /// The communication step of the experiment.
    fn step_size(&mut self, h: f64) -> PyResult<()> {
        self.builder()?.step_size(h);
        Ok(())
    }

    /// The algorithm: "propagating", "jacobi" or "gauss-seidel".
    fn algorithm(&mut self, name: &str) -> PyResult<()> {
        let a = engine::AlgorithmKind::parse(name).or_py()?;
        self.builder()?.algorithm(a);
        Ok(())
    }

    /// The system, checked and ordered; the builder is spent.
    fn build(&mut self) -> PyResult<PySystem> {
        let mut b = self
            .inner
            .take()
            .ok_or_else(|| StateError::new_err("this builder has built its system"))?;
        Ok(PySystem {
            inner: Arc::new(b.build().or_py()?),
            lone_fmu: false,
        })
    }
}

/// A typed handle of a variable (`System.var`).
macro_rules! any_var {
    ($($variant:ident($t:ty)),* $(,)?) => {
        #[derive(Clone)]
        enum AnyVar { $($variant(engine::Var<$t>)),* }

        impl AnyVar {
            fn resolve(system: &EngineSystem, name: &str, ty: VarType) -> engine::Result<Self> {
                Ok(match ty {
                    $(VarType::$variant => AnyVar::$variant(system.var::<$t>(name)?),)*
                })
            }
            fn get(&self, x: &mut EngineExecution) -> engine::Result<Value> {
                Ok(match self { $(AnyVar::$variant(v) => engine::Kind::into_value(x.get(v)?),)* })
            }
            fn read(&self, view: &mut engine::View<'_, '_>) -> engine::Result<Value> {
                Ok(match self { $(AnyVar::$variant(v) => engine::Kind::into_value(view.get(v)?),)* })
            }
            fn set(&self, x: &mut EngineExecution, value: Value) -> engine::Result<()> {
                match (self, value) {
                    $((AnyVar::$variant(v), Value::$variant(y)) => x.set(v, y),)*
                    (_, other) => Err(engine::Error::Variable(format!("{other:?} is not of the handle's type"))),
                }
            }
        }
    };
}

any_var!(
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
    Float32(f32),
    Int8(i8),
    UInt8(u8),
    Int16(i16),
    UInt16(u16),
    UInt32(u32),
    Int64(i64),
    UInt64(u64),
    Binary(Vec<u8>),
);

#[pyclass(name = "Var", module = "cosim_engine", frozen)]
struct PyVar {
    var: AnyVar,
    name: String,
    ty: VarType,
}

impl PyVar {
    fn resolve(system: &EngineSystem, name: &str) -> PyResult<Self> {
        let (_, v) = system.variable(name).or_py()?;
        let ty = v.ty;
        Ok(PyVar {
            var: AnyVar::resolve(system, name, ty).or_py()?,
            name: name.to_string(),
            ty,
        })
    }
}

#[pymethods]
impl PyVar {
    /// `component.variable`.
    #[getter]
    fn name(&self) -> String {
        self.name.clone()
    }

    /// Its type: Real, Integer, Boolean, String, or an FMI 3.0 type's name.
    #[getter]
    fn r#type(&self) -> &'static str {
        self.ty.name()
    }

    fn __repr__(&self) -> String {
        format!("Var({:?}: {})", self.name, self.ty.name())
    }
}

/// An execution of a system: instantiates, initialises, steps, reads and sets, resets,
/// terminates. The engine runs with the GIL released; one execution is used by one thread at
/// a time (a second thread waits for the first's call to end).
#[pyclass(name = "Execution", module = "cosim_engine", frozen)]
struct PyExecution {
    inner: Mutex<EngineExecution>,
    system: Arc<EngineSystem>,
    /// The engine's ids of the Python observers, by the index `add_observer` returned.
    observers: Mutex<Vec<engine::ObserverId>>,
}

impl PyExecution {
    fn with<T: Send>(
        &self,
        py: Python<'_>,
        f: impl FnOnce(&mut EngineExecution) -> engine::Result<T> + Send,
    ) -> PyResult<T> {
        py.detach(|| {
            let mut x = self
                .inner
                .lock()
                .map_err(|_| engine::Error::State("the execution's lock was poisoned".into()))?;
            f(&mut x)
        })
        .or_py()
    }
}

#[pymethods]
impl PyExecution {
    /// An execution of `system` at the communication step `step` (s) (default: the
    /// system's step, else 2 ms).
    #[new]
    #[pyo3(signature = (system, step = None))]
    fn new(system: &PySystem, step: Option<f64>) -> PyResult<Self> {
        let h = step.or(system.inner.experiment.step_size).unwrap_or(0.002);
        Ok(PyExecution {
            inner: Mutex::new(EngineExecution::new(Arc::clone(&system.inner), h).or_py()?),
            system: Arc::clone(&system.inner),
            observers: Mutex::new(Vec::new()),
        })
    }

    /// Instantiates (if not yet), sets the start values and initialises.
    fn initialize(&self, py: Python<'_>) -> PyResult<()> {
        self.with(py, |x| x.initialize())
    }

    /// One communication step (initialising first if needed).
    fn step(&self, py: Python<'_>) -> PyResult<()> {
        self.with(py, |x| x.step())
    }

    /// Steps until time `t` (at most `max_steps` steps).
    #[pyo3(signature = (t, max_steps = 100_000_000))]
    fn simulate_until(&self, py: Python<'_>, t: f64, max_steps: u64) -> PyResult<()> {
        self.with(py, |x| x.simulate_until(t, max_steps))
    }

    /// The value of a variable (`component.variable`, or a `Var` handle): float, int, bool,
    /// str or bytes as its type is.
    fn get(&self, py: Python<'_>, var: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
        let value = if let Ok(h) = var.cast::<PyVar>() {
            let h = h.get().var.clone();
            self.with(py, move |x| h.get(x))?
        } else {
            let name: String = var.extract()?;
            self.with(py, move |x| x.value_of(&name))?
        };
        value_to_py(py, value)
    }

    /// Sets a variable: before initialisation its start value, while running at once.
    fn set(
        &self,
        py: Python<'_>,
        var: &Bound<'_, PyAny>,
        value: &Bound<'_, PyAny>,
    ) -> PyResult<()> {
        if let Ok(h) = var.cast::<PyVar>() {
            let h = h.get();
            let v = py_to_value(&h.name, h.ty, value)?;
            let handle = h.var.clone();
            return self.with(py, move |x| handle.set(x, v));
        }
        let name: String = var.extract()?;
        let (_, v) = self.system.variable(&name).or_py()?;
        let v = py_to_value(&name, v.ty, value)?;
        self.with(py, move |x| x.set_value(&name, v))
    }

    /// The current time.
    #[getter]
    fn time(&self, py: Python<'_>) -> PyResult<f64> {
        self.with(py, |x| Ok(x.time()))
    }

    /// Steps taken since initialisation.
    #[getter]
    fn steps(&self, py: Python<'_>) -> PyResult<u64> {
        self.with(py, |x| Ok(x.steps()))
    }

    /// Back to the state after instantiation, the system's parameters again.
    fn reset(&self, py: Python<'_>) -> PyResult<()> {
        self.with(py, |x| x.reset())
    }

    /// Ends the run.
    fn terminate(&self, py: Python<'_>) -> PyResult<()> {
        self.with(py, |x| x.terminate())
    }

    /// Calls `callback(time, values)` at every communication point from now on, `values` the
    /// tuple of `variables` (names or `Var` handles) at that point; returns the observer's id.
    #[pyo3(signature = (callback, variables = Vec::new()))]
    fn add_observer(
        &self,
        py: Python<'_>,
        callback: Py<PyAny>,
        variables: Vec<Bound<'_, PyAny>>,
    ) -> PyResult<u64> {
        if !callback.bind(py).is_callable() {
            return Err(PyTypeError::new_err("the observer must be callable"));
        }
        let mut vars = Vec::with_capacity(variables.len());
        for v in &variables {
            vars.push(match v.cast::<PyVar>() {
                Ok(h) => h.get().var.clone(),
                Err(_) => PyVar::resolve(&self.system, &v.extract::<String>()?)?.var,
            });
        }
        let id = self.with(py, move |x| {
            Ok(x.add_observer(PyObserver { callback, vars }))
        })?;
        let mut ids = self
            .observers
            .lock()
            .map_err(|_| StateError::new_err("the execution's lock was poisoned"))?;
        ids.push(id);
        Ok(ids.len() as u64 - 1)
    }

    /// Removes the observer `id` (from `add_observer`); False if it was removed before.
    fn remove_observer(&self, py: Python<'_>, id: u64) -> PyResult<bool> {
        let handle = {
            let ids = self
                .observers
                .lock()
                .map_err(|_| StateError::new_err("the execution's lock was poisoned"))?;
            *ids.get(id as usize)
                .ok_or_else(|| StateError::new_err(format!("no observer {id}")))?
        };
        self.with(py, move |x| {
            Ok(x.remove_observer::<PyObserver>(handle).is_some())
        })
    }

    /// The FMUs' messages since the last call: (component, level, category, text) each.
    fn messages(&self, py: Python<'_>) -> PyResult<Vec<(String, String, String, String)>> {
        let m = self.with(py, |x| Ok(x.take_messages()))?;
        Ok(messages(&m))
    }
}

/// An observer written in Python: at each communication point the engine reads `vars` and
/// calls `callback(time, values)` with the GIL taken back for the call; an exception the
/// callback raises fails the run as an observer error with its text.
struct PyObserver {
    callback: Py<PyAny>,
    vars: Vec<AnyVar>,
}

impl engine::Observer for PyObserver {
    fn observe(&mut self, point: &mut engine::Point<'_, '_>) -> engine::ObserverResult {
        let values = self
            .vars
            .iter()
            .map(|v| v.read(&mut point.view))
            .collect::<engine::Result<Vec<Value>>>()?;
        let time = point.time;
        Python::attach(|py| -> PyResult<()> {
            let items = values
                .into_iter()
                .map(|v| value_to_py(py, v))
                .collect::<PyResult<Vec<_>>>()?;
            let tuple = pyo3::types::PyTuple::new(py, items)?;
            self.callback.call1(py, (time, tuple))?;
            Ok(())
        })
        .map_err(|e| format!("the Python observer raised {e}").into())
    }
}

fn messages(m: &engine::Messages) -> Vec<(String, String, String, String)> {
    m.messages
        .iter()
        .map(|m| {
            (
                m.component.clone(),
                m.level.to_string(),
                m.category.clone(),
                m.text.clone(),
            )
        })
        .collect()
}

/// What `simulate` returns: `time` and one numpy array per recorded variable (every number
/// as a float; Strings and Binaries are not recorded here), the FMUs' messages, the steps
/// taken and who ended the run early, if anyone.
#[pyclass(name = "Result", module = "cosim_engine", frozen)]
struct PyResult_ {
    names: Vec<String>,
    columns: Py<PyDict>,
    #[pyo3(get)]
    messages: Vec<(String, String, String, String)>,
    #[pyo3(get)]
    steps: u64,
    /// (component, time) of a component that ended the simulation, else None.
    #[pyo3(get)]
    ended: Option<(String, f64)>,
}

#[pymethods]
impl PyResult_ {
    /// The time of each row.
    #[getter]
    fn time(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        Ok(self
            .columns
            .bind(py)
            .get_item("time")?
            .expect("time")
            .unbind())
    }

    /// The recorded variables' names, `time` first.
    #[getter]
    fn names(&self) -> Vec<String> {
        self.names.clone()
    }

    /// `{name: array}`, `time` included.
    #[getter]
    fn columns(&self, py: Python<'_>) -> Py<PyDict> {
        self.columns.clone_ref(py)
    }

    fn __getitem__(&self, py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
        match self.columns.bind(py).get_item(name)? {
            Some(a) => Ok(a.unbind()),
            None => Err(pyo3::exceptions::PyKeyError::new_err(format!(
                "{name} was not recorded"
            ))),
        }
    }

    fn __contains__(&self, name: &str) -> bool {
        self.names.iter().any(|n| n == name)
    }

    fn __len__(&self) -> usize {
        self.names.len()
    }

    fn __repr__(&self) -> String {
        format!("Result({} columns, {} steps)", self.names.len(), self.steps)
    }
}

fn result_of(
    py: Python<'_>,
    table: engine::Table,
    messages_: Vec<(String, String, String, String)>,
    steps: u64,
    ended: Option<(String, f64)>,
) -> PyResult<PyResult_> {
    let columns = PyDict::new(py);
    for (name, col) in table.header.iter().zip(table.columns) {
        let a = PyArray1::from_vec(py, col);
        a.readwrite().make_nonwriteable();
        columns.set_item(name, a)?;
    }
    Ok(PyResult_ {
        names: table.header,
        columns: columns.unbind(),
        messages: messages_,
        steps,
        ended,
    })
}

/// One run of a system file, as `flexarm-cosim simulate` makes it (the same start, stop,
/// step and algorithm rules), recorded in memory; see the stubs for the arguments. A run that
/// fails raises the engine's error with what was recorded up to the failure as its `result`.
#[pyfunction]
#[pyo3(signature = (path, stop = None, step = None, parameters = None, outputs = None, algorithm = None, max_steps = 100_000_000))]
#[allow(clippy::too_many_arguments)]
fn simulate(
    py: Python<'_>,
    path: &Bound<'_, PyAny>,
    stop: Option<f64>,
    step: Option<f64>,
    parameters: Option<&Bound<'_, PyDict>>,
    outputs: Option<Vec<String>>,
    algorithm: Option<String>,
    max_steps: u64,
) -> PyResult<PyResult_> {
    let system = match path.cast::<PySystem>() {
        Ok(s) => {
            if parameters.is_some() {
                return Err(PyTypeError::new_err(
                    "parameters go to System.open when simulate is given a System",
                ));
            }
            let s = s.get();
            PySystem {
                inner: Arc::clone(&s.inner),
                lone_fmu: s.lone_fmu,
            }
        }
        Err(_) => PySystem::open(py, path.extract()?, parameters, false)?,
    };
    let plan = engine::plan::plan(&system.inner, system.lone_fmu, stop, step).or_py()?;
    let kind = match algorithm
        .as_deref()
        .or(system.inner.experiment.algorithm.as_deref())
    {
        Some(name) => engine::AlgorithmKind::parse(name).or_py()?,
        None => engine::AlgorithmKind::default(),
    };
    let sys = Arc::clone(&system.inner);
    let outcome = py.detach(move || -> engine::Result<_> {
        let recorder = Recorder::new(&sys, &Output::Memory, outputs.as_deref())?;
        let mut x = EngineExecution::new(Arc::clone(&sys), plan.step)?;
        x.set_start(plan.start)?;
        x.set_algorithm(kind.build())?;
        let id = x.add_observer(recorder);
        let ran = x
            .initialize()
            .and_then(|()| x.simulate_until(plan.stop, max_steps))
            .and_then(|()| x.terminate());
        let ended = x.ended().map(|e| (e.component.clone(), e.time));
        let steps = x.steps();
        let table = x
            .remove_observer::<Recorder>(id)
            .and_then(Recorder::into_table)
            .unwrap_or_default();
        let messages = x.take_messages();
        Ok((ran, table, messages, steps, ended))
    });
    let (ran, table, messages_, steps, ended) = outcome.or_py()?;
    let result = result_of(py, table, messages(&messages_), steps, ended)?;
    match ran {
        Ok(()) => Ok(result),
        Err(e) => {
            let e = if messages_.messages.is_empty() {
                e
            } else {
                e.with_appendix(&messages_.summary())
            };
            let err = to_py(e);
            err.value(py).setattr("result", Py::new(py, result)?)?;
            Err(err)
        }
    }
}

/// An error of the studies' library: the engine's error of its kind where one is behind it,
/// else `Error` of kind "sweep"; the text with its causes.
fn anyhow_to_py(e: anyhow::Error) -> PyErr {
    let text = format!("{e:#}");
    match e.downcast::<engine::Error>() {
        Ok(inner) => {
            let err = to_py(inner);
            Python::attach(|py| {
                let _ = err.value(py).setattr("args", (text,));
            });
            err
        }
        Err(_) => {
            let err = Error::new_err(text);
            Python::attach(|py| {
                let _ = err.value(py).setattr("kind", "sweep");
            });
            err
        }
    }
}

/// The sweep of `flexarm-cosim sweep`: every case of `spec` (a TOML spec's path, or its
/// text) on `jobs` threads, the table as `{column: values}`: `case` as int64, the swept
/// parameters and the figures as float64 (NaN where a failed case has none), `error` as a
/// list of str (empty for a case that ran).
#[pyfunction]
#[pyo3(signature = (spec, jobs = 1))]
fn sweep(py: Python<'_>, spec: &Bound<'_, PyAny>, jobs: usize) -> PyResult<Py<PyDict>> {
    use flexarm_cosim::sweep::{Progress, Spec, run_jobs};
    let spec = match spec.extract::<PathBuf>() {
        Ok(p) if p.extension().is_some_and(|e| e == "toml") || p.is_file() => Spec::read(&p),
        _ => Spec::from_text(&spec.extract::<String>()?),
    }
    .map_err(anyhow_to_py)?;
    let table = py
        .detach(|| -> anyhow::Result<String> {
            let system = Arc::new(EngineSystem::open(&spec.system)?);
            let scratch = std::env::temp_dir();
            run_jobs(&spec, &system, jobs, &scratch, false, &Progress::Quiet)
        })
        .map_err(anyhow_to_py)?;
    let mut r = csv::Reader::from_reader(table.as_bytes());
    let header: Vec<String> = r
        .headers()
        .map_err(|e| Error::new_err(format!("the sweep's table: {e}")))?
        .iter()
        .map(str::to_string)
        .collect();
    let mut columns: Vec<Vec<String>> = vec![Vec::new(); header.len()];
    for row in r.records() {
        let row = row.map_err(|e| Error::new_err(format!("the sweep's table: {e}")))?;
        for (c, f) in columns.iter_mut().zip(row.iter()) {
            c.push(f.to_string());
        }
    }
    let out = PyDict::new(py);
    for (name, col) in header.iter().zip(columns) {
        match name.as_str() {
            "error" => out.set_item(name, col)?,
            "case" => {
                let ks: Vec<i64> = col.iter().map(|x| x.parse().unwrap_or(-1)).collect();
                out.set_item(name, PyArray1::from_vec(py, ks))?
            }
            _ => {
                let xs: Vec<f64> = col.iter().map(|x| x.parse().unwrap_or(f64::NAN)).collect();
                out.set_item(name, PyArray1::from_vec(py, xs))?
            }
        }
    }
    Ok(out.unbind())
}

#[pymodule]
fn _cosim_engine(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_class::<PySystem>()?;
    m.add_class::<PySystemBuilder>()?;
    m.add_class::<PyExecution>()?;
    m.add_class::<PyVar>()?;
    m.add_class::<PyResult_>()?;
    m.add("Error", py.get_type::<Error>())?;
    m.add("SystemError", py.get_type::<SystemError>())?;
    m.add("LoadError", py.get_type::<LoadError>())?;
    m.add("VariableError", py.get_type::<VariableError>())?;
    m.add("FmuError", py.get_type::<FmuError>())?;
    m.add("LimitError", py.get_type::<LimitError>())?;
    m.add("StateError", py.get_type::<StateError>())?;
    m.add("ObserverError", py.get_type::<ObserverError>())?;
    Ok(())
}

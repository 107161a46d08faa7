//! An execution: a system's FMUs instantiated, given their parameters, initialised in
//! dependency order, then stepped by hand (`step`) or to a time (`simulate_until`) by an
//! algorithm, watched by observers; terminated, or reset and run again on the same instances.

use crate::Causality;
use crate::algorithm::{Algorithm, AlgorithmKind};
use crate::cache::ValueCache;
use crate::description::Variable;
use crate::instances::{Instances, calls, each};
use crate::manipulator::Manipulator;
use crate::messages::{Capture, Forward, MessageLog, Messages};
use crate::observer::{Observer, Point, StepDone};
use crate::slave::{Function, Slave};
use crate::ssp::Value;
use crate::system::{Parameter, System};
use crate::variable::{Kind, Var};
use crate::view::{View, Writer};
use crate::{Error, Result};
use std::sync::Arc;
use std::time::Instant;

/// Identifies an observer added to an execution.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ObserverId(u64);

/// Identifies a manipulator added to an execution.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ManipulatorId(u64);

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum State {
    /// Instantiated (or reset): parameters, start, step and algorithm may change.
    Instantiated,
    /// Initialised: stepping.
    Running,
    /// Terminated: only `reset` is left.
    Terminated,
    /// A call failed: the instances may be in the error state; only `reset` is left.
    Failed,
}

/// A system being run. It owns (a share of) its system, so a program can keep both in one
/// struct, and it is `Send`: an execution moves to another thread (it is never used from two at
/// once).
pub struct Execution {
    system: Arc<System>,
    instances: Vec<Box<dyn Slave>>,
    /// The Real values read at the current communication point.
    cache: ValueCache,
    parameters: Vec<Vec<Parameter>>,
    algorithm: Box<dyn Algorithm>,
    observers: Vec<(ObserverId, Box<dyn Observer>)>,
    manipulators: Vec<(ManipulatorId, Box<dyn Manipulator>)>,
    next_observer: u64,
    capture: Arc<Capture>,
    start: f64,
    step_size: f64,
    steps: u64,
    state: State,
    /// A component ended the simulation (`Slave::take_end`): the run is over at its time.
    ended: Option<Ended>,
}

/// A component ended the simulation (an FMU: FMI 2.0 fmi2Discard with fmi2Terminated, FMI 3.0
/// terminateSimulation): the run is over, normally, at the component's last successful time,
/// the point at that time recorded like any other.
#[derive(Clone, Debug, PartialEq)]
pub struct Ended {
    /// The component that ended it.
    pub component: String,
    /// Its last successful time: the run's last point.
    pub time: f64,
}

impl std::fmt::Display for Ended {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} ended the simulation at t = {}",
            self.component, self.time
        )
    }
}

fn observer_error(e: Box<dyn std::error::Error + Send + Sync>) -> Error {
    Error::Observer(e.to_string())
}

/// `remove_X` (removes the X `id` and returns it, if it is of the type asked for) and `X`
/// (a reference to it, likewise) for one of the execution's lists of boxed trait objects.
macro_rules! typed_access {
    ($remove:ident, $get:ident, $list:ident, $trait:ident, $id:ty, $what:literal) => {
        #[doc = concat!("Removes the ", $what, " `id` and returns it, if it is one of type `T`.")]
        pub fn $remove<T: $trait>(&mut self, id: $id) -> Option<T> {
            let k = self.$list.iter().position(|(i, _)| *i == id)?;
            let any: &dyn std::any::Any = &*self.$list[k].1;
            if !any.is::<T>() {
                return None;
            }
            let (_, x) = self.$list.remove(k);
            let any: Box<dyn std::any::Any> = x;
            any.downcast::<T>().ok().map(|b| *b)
        }

        #[doc = concat!("The ", $what, " `id`, if it is one of type `T`.")]
        pub fn $get<T: $trait>(&self, id: $id) -> Option<&T> {
            let (_, x) = self.$list.iter().find(|(i, _)| *i == id)?;
            let any: &dyn std::any::Any = &**x;
            any.downcast_ref::<T>()
        }
    };
}

impl Execution {
    /// An execution of `system` (a `System`, or an `Arc` of one shared by several executions),
    /// with the system's parameters, its start time, the communication step `step_size` and the
    /// default algorithm (propagating). The slaves are instantiated when first needed
    /// (`initialize`, or a read before it); their messages are this execution's
    /// (`take_messages`).
    pub fn new(system: impl Into<Arc<System>>, step_size: f64) -> Result<Self> {
        check_step(step_size)?;
        let system: Arc<System> = system.into();
        Ok(Execution {
            instances: Vec::new(),
            cache: ValueCache::new(&system.components),
            parameters: system
                .components
                .iter()
                .map(|c| c.parameters.clone())
                .collect(),
            algorithm: AlgorithmKind::default().build(),
            observers: Vec::new(),
            manipulators: Vec::new(),
            next_observer: 0,
            capture: Arc::new(Capture::default()),
            start: system.experiment.start_time,
            system,
            step_size,
            steps: 0,
            state: State::Instantiated,
            ended: None,
        })
    }

    /// Instantiates every component if that was not done yet.
    fn instantiate(&mut self) -> Result<()> {
        if self.instances.len() == self.system.components.len() {
            return Ok(());
        }
        self.instances.clear();
        self.cache.forget_all();
        for c in &self.system.components {
            match c
                .model
                .instantiate(&c.name, &MessageLog::new(&self.capture, &c.name))
            {
                Ok(i) => self.instances.push(i),
                Err(e) => {
                    self.state = State::Failed;
                    return Err(e);
                }
            }
        }
        Ok(())
    }

    fn fmus(&mut self) -> Instances<'_> {
        Instances {
            inner: &mut self.instances,
            components: &self.system.components,
            cache: &mut self.cache,
        }
    }

    fn before_initialisation(&self, what: &str) -> Result<()> {
        if self.state != State::Instantiated {
            return Err(Error::State(format!(
                "{what}: only before initialisation (the execution is {:?}; reset it first)",
                self.state
            )));
        }
        Ok(())
    }

    /// The system.
    pub fn system(&self) -> &Arc<System> {
        &self.system
    }

    /// The current communication point: start + steps x step size.
    pub fn time(&self) -> f64 {
        match &self.ended {
            Some(e) => e.time,
            None => self.start + self.steps as f64 * self.step_size,
        }
    }

    /// Whether a component ended the simulation, who and when (`Ended`): the run is over;
    /// `terminate` and `reset` remain.
    pub fn ended(&self) -> Option<&Ended> {
        self.ended.as_ref()
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The communication step.
    pub fn step_size(&self) -> f64 {
        self.step_size
    }

    /// The algorithm's name.
    pub fn algorithm(&self) -> &str {
        self.algorithm.name()
    }

    /// Whether the execution is instantiated (or reset) and not yet initialised.
    pub fn is_instantiated(&self) -> bool {
        self.state == State::Instantiated
    }

    /// Whether the execution is initialised and may step.
    pub fn is_running(&self) -> bool {
        self.state == State::Running
    }

    /// Replaces the algorithm (before initialisation).
    pub fn set_algorithm(&mut self, algorithm: Box<dyn Algorithm>) -> Result<()> {
        self.before_initialisation("set_algorithm")?;
        self.algorithm = algorithm;
        Ok(())
    }

    /// The start time (before initialisation; default: the system's DefaultExperiment).
    pub fn set_start(&mut self, t: f64) -> Result<()> {
        self.before_initialisation("set_start")?;
        if !t.is_finite() {
            return Err(Error::Limit(format!(
                "the start time must be finite, got {t}"
            )));
        }
        self.start = t;
        Ok(())
    }

    /// The communication step (before initialisation).
    pub fn set_step_size(&mut self, h: f64) -> Result<()> {
        self.before_initialisation("set_step_size")?;
        check_step(h)?;
        self.step_size = h;
        Ok(())
    }

    /// Sets `component.variable` (a parameter or an input) to `value` at initialisation, after
    /// the system's parameter files (before initialisation).
    pub fn set_parameter(&mut self, name: &str, value: Value) -> Result<()> {
        self.before_initialisation("set_parameter")?;
        self.push_start(name, value, "set_parameter")
    }

    /// A start value for initialisation: the variable must be a parameter or an input.
    fn push_start(&mut self, name: &str, value: Value, origin: &str) -> Result<()> {
        let system = Arc::clone(&self.system);
        let (ci, v) = system.variable(name)?;
        if !matches!(v.causality, Causality::Parameter | Causality::Input) {
            return Err(Error::Variable(format!(
                "{name} is a {}, not a parameter or an input",
                v.causality
            )));
        }
        let Some(value) = value.to_type(v.ty) else {
            return Err(Error::Variable(format!(
                "{name} is a {} variable, the value {value:?} is not",
                v.ty.name()
            )));
        };
        self.parameters[ci].push(Parameter {
            variable: v.clone(),
            value,
            origin: origin.into(),
        });
        Ok(())
    }

    /// The value of the variable `var` (a handle from `System::var`): no name is looked up.
    pub fn get<T: Kind>(&mut self, var: &Var<T>) -> Result<T> {
        var.check(self.system.id)?;
        self.instantiate()?;
        T::get(&mut self.fmus(), var.component, var.vr).map_err(|e| e.context(var.name()))
    }

    /// Sets the variable `var`: before initialisation its start value (a parameter or an
    /// input, set at initialisation after the system's parameter files); while running, at
    /// once (an input, or a parameter the model lets change; an input a connection feeds is
    /// overwritten at the next exchange).
    pub fn set<T: Kind>(&mut self, var: &Var<T>, value: T) -> Result<()> {
        var.check(self.system.id)?;
        match self.state {
            State::Instantiated => self.push_start(var.name(), value.into_value(), "set"),
            State::Running => T::set(&mut self.fmus(), var.component, var.vr, &value)
                .map_err(|e| e.context(var.name())),
            s => Err(Error::State(format!(
                "set {}: the execution is {s:?}; reset it to run again",
                var.name()
            ))),
        }
    }

    /// Sets a parameter from text, `component.variable=value` (`System::set_parameter_text`).
    pub fn set_parameter_text(&mut self, item: &str, origin: &str) -> Result<()> {
        self.before_initialisation("set_parameter_text")?;
        let (ci, p) = crate::system::parse_setting(&self.system, item, origin)?;
        self.parameters[ci].push(p);
        Ok(())
    }

    /// Adds an observer; it sees the run from its next stage on.
    pub fn add_observer<O: Observer>(&mut self, observer: O) -> ObserverId {
        let id = ObserverId(self.next_observer);
        self.next_observer += 1;
        self.observers.push((id, Box::new(observer)));
        id
    }

    /// Adds a manipulator; it acts from the next communication point on (after the exchange,
    /// before the observers).
    pub fn add_manipulator<M: Manipulator>(&mut self, manipulator: M) -> ManipulatorId {
        let id = ManipulatorId(self.next_observer);
        self.next_observer += 1;
        self.manipulators.push((id, Box::new(manipulator)));
        id
    }

    typed_access!(
        remove_manipulator,
        manipulator,
        manipulators,
        Manipulator,
        ManipulatorId,
        "manipulator"
    );
    typed_access!(
        remove_observer,
        observer,
        observers,
        Observer,
        ObserverId,
        "observer"
    );

    /// Marks the execution failed and lets every observer write out what it has: the error
    /// returned is `e` (with a note if an observer could not finish).
    fn fail(&mut self, e: Error) -> Error {
        self.state = State::Failed;
        match self.finish_observers() {
            Ok(()) => e,
            Err(f) => e.with_appendix(&format!("(and then: {f})")),
        }
    }

    fn finish_observers(&mut self) -> Result<()> {
        let mut first = None;
        for (_, o) in &mut self.observers {
            if let Err(e) = o.finished()
                && first.is_none()
            {
                first = Some(observer_error(e));
            }
        }
        first.map_or(Ok(()), Err)
    }

    /// fmi2SetupExperiment, the parameters, initialisation mode with the initial inputs set by
    /// the algorithm in feedthrough order, then the first exchange at the start time, which
    /// the observers see.
    pub fn initialize(&mut self) -> Result<()> {
        self.before_initialisation("initialize")?;
        let result = self.initialize_inner();
        result.map_err(|e| self.fail(e))
    }

    fn initialize_inner(&mut self) -> Result<()> {
        self.instantiate()?;
        self.algorithm.setup(&self.system)?;
        let start = self.start;
        let parameters = std::mem::take(&mut self.parameters);
        let set = (|| {
            let mut fmus = self.fmus();
            each(
                &mut fmus,
                Function::SetupExperiment,
                "",
                calls::setup_experiment(start),
            )?;
            for (ci, list) in parameters.iter().enumerate() {
                for p in list {
                    set_value(&mut fmus, ci, &p.variable, &p.value).map_err(|e| {
                        e.context(format!(
                            "{}: parameter {} from {}",
                            fmus.name(ci),
                            p.variable.name,
                            p.origin
                        ))
                    })?;
                }
            }
            Ok::<(), Error>(())
        })();
        self.parameters = parameters;
        set?;
        let hint = " (see the FMU's messages)";
        let mut fmus = Instances {
            inner: &mut self.instances,
            components: &self.system.components,
            cache: &mut self.cache,
        };
        each(
            &mut fmus,
            Function::EnterInitializationMode,
            hint,
            calls::enter_initialization_mode,
        )?;
        self.algorithm
            .initialize(&mut fmus, start)
            .map_err(|e| e.context("initialisation"))?;
        each(
            &mut fmus,
            Function::ExitInitializationMode,
            hint,
            calls::exit_initialization_mode,
        )?;
        self.state = State::Running;
        self.steps = 0;
        self.ended = None;
        self.algorithm
            .exchange(&mut fmus, start)
            .map_err(|e| e.context(format!("t = {start}")))?;
        let run = crate::observer::RunStart {
            time: start,
            step_size: self.step_size,
            algorithm: self.algorithm.name(),
        };
        for (_, o) in &mut self.observers {
            o.started(&run).map_err(observer_error)?;
        }
        at_point(
            &mut fmus,
            &self.system,
            &mut *self.algorithm,
            &mut self.manipulators,
            &mut self.observers,
            start,
            0,
        )
    }

    /// One communication step: initialises first if that was not done; the algorithm steps
    /// the FMUs and exchanges at the new point; the observers see it.
    pub fn step(&mut self) -> Result<()> {
        match self.state {
            State::Instantiated => self.initialize()?,
            State::Running => {}
            s => {
                return Err(Error::State(format!(
                    "step: the execution is {s:?}; reset it to run again"
                )));
            }
        }
        if let Some(e) = &self.ended {
            return Err(Error::State(format!(
                "step: {e}, so the run is over; reset it to run again"
            )));
        }
        let result = self.step_inner();
        result.map_err(|e| self.fail(e))
    }

    fn step_inner(&mut self) -> Result<()> {
        let t = self.time();
        let h = self.step_size;
        let started = Instant::now();
        let mut fmus = Instances {
            inner: &mut self.instances,
            components: &self.system.components,
            cache: &mut self.cache,
        };
        self.algorithm.do_step(&mut fmus, t, h)?;
        self.steps += 1;
        let mut now = self.start + self.steps as f64 * h;
        // a component that ended the simulation ends the run at its last successful time (the
        // earliest, if several did), within the step
        let mut ended: Option<Ended> = None;
        for (ci, slave) in fmus.inner.iter_mut().enumerate() {
            if let Some(at) = slave.take_end() {
                let at = if at.is_finite() {
                    at.clamp(t, now)
                } else {
                    now
                };
                if ended.as_ref().is_none_or(|e| at < e.time) {
                    ended = Some(Ended {
                        component: self.system.components[ci].name.clone(),
                        time: at,
                    });
                }
            }
        }
        if let Some(e) = &ended {
            now = e.time;
        }
        self.algorithm
            .exchange(&mut fmus, now)
            .map_err(|e| e.context(format!("t = {now}")))?;
        let done = StepDone {
            steps: self.steps,
            time: now,
            step_size: h,
            wall: started.elapsed(),
        };
        at_point(
            &mut fmus,
            &self.system,
            &mut *self.algorithm,
            &mut self.manipulators,
            &mut self.observers,
            now,
            self.steps,
        )?;
        for (_, o) in &mut self.observers {
            o.step_complete(&done).map_err(observer_error)?;
        }
        self.ended = ended;
        Ok(())
    }

    /// Steps until the communication point nearest `t` from below or at it: the number of
    /// steps from the start is `limits::step_count(start, t, h, max_steps)`, rounded as the
    /// command line counts them. Initialises first if that was not done.
    pub fn simulate_until(&mut self, t: f64, max_steps: u64) -> Result<()> {
        let target = crate::limits::step_count(self.start, t, self.step_size, max_steps)?;
        if self.state == State::Instantiated {
            self.initialize()?;
        }
        while self.steps < target && self.ended.is_none() {
            self.step()?;
        }
        Ok(())
    }

    /// Reads a numeric variable, `component.variable`, as f64 ([`Value::as_f64`]: an Integer
    /// exactly, a Boolean as 0 or 1, a 64-bit integer rounded beyond 2^53).
    pub fn value(&mut self, name: &str) -> Result<f64> {
        let (ci, v) = self.system.variable(name)?;
        let (vr, ty) = (v.vr, v.ty);
        if !ty.is_numeric() {
            return Err(Error::Variable(format!(
                "{name} is a {}; value reads numbers (value_of reads any type)",
                ty.name()
            )));
        }
        self.instantiate()?;
        let value = self.fmus().value(ci, vr, ty)?;
        Ok(value.as_f64().unwrap_or(f64::NAN))
    }

    /// Reads `component.variable`, of any type.
    pub fn value_of(&mut self, name: &str) -> Result<Value> {
        let (ci, v) = self.system.variable(name)?;
        let (vr, ty) = (v.vr, v.ty);
        self.instantiate()?;
        self.fmus().value(ci, vr, ty)
    }

    /// Sets `component.variable`: before initialisation its start value (as `set_parameter`),
    /// while running at once (as `set`). An input that a connection feeds is overwritten at
    /// the next exchange.
    pub fn set_value(&mut self, name: &str, value: Value) -> Result<()> {
        match self.state {
            State::Instantiated => return self.push_start(name, value, "set_value"),
            State::Running => {}
            s => {
                return Err(Error::State(format!(
                    "set_value {name}: the execution is {s:?}; reset it to run again"
                )));
            }
        }
        let system = Arc::clone(&self.system);
        let (ci, v) = system.variable(name)?;
        let v = v.clone();
        let mut fmus = self.fmus();
        set_value(&mut fmus, ci, &v, &value).map_err(|e| e.context(name))
    }

    /// Calls `f` with a read-only view of the slaves, for reading many variables at once
    /// (a batch of value references of one component in one call).
    pub fn read<R>(&mut self, f: impl FnOnce(&mut View<'_, '_>) -> Result<R>) -> Result<R> {
        self.instantiate()?;
        let system = self.system.id;
        let mut view = View {
            fmus: &mut self.fmus(),
            system,
        };
        f(&mut view)
    }

    /// Lets the observers write out what they recorded, then fmi2Terminate on every FMU.
    pub fn terminate(&mut self) -> Result<()> {
        if self.state != State::Running {
            return Err(Error::State(format!(
                "terminate: the execution is {:?}",
                self.state
            )));
        }
        let finished = self.finish_observers();
        let mut fmus = self.fmus();
        let terminated = each(&mut fmus, Function::Terminate, "", calls::terminate);
        self.state = if terminated.is_ok() {
            State::Terminated
        } else {
            State::Failed
        };
        finished?;
        terminated
    }

    /// Back to the instantiated state, for another run on the same instances: fmi2Reset on
    /// every FMU (after a failure: fresh instances, since a failed instance may refuse it),
    /// the parameters back to the system's, the observers and manipulators removed (they
    /// belonged to the run).
    pub fn reset(&mut self) -> Result<()> {
        self.observers.clear();
        self.manipulators.clear();
        self.parameters = self
            .system
            .components
            .iter()
            .map(|c| c.parameters.clone())
            .collect();
        self.steps = 0;
        self.ended = None;
        if self.state == State::Failed || self.instances.len() != self.system.components.len() {
            // new instances at the next initialisation
            self.instances.clear();
            self.state = State::Instantiated;
            return Ok(());
        }
        let mut fmus = self.fmus();
        match each(&mut fmus, Function::Reset, "", calls::reset) {
            Ok(()) => {
                self.state = State::Instantiated;
                Ok(())
            }
            Err(e) => {
                self.state = State::Failed;
                Err(e)
            }
        }
    }

    /// How many Real values were served without an FMU call so far: read again at the same
    /// communication point (an observer recording what the exchange read) and unchanged since
    /// by a step or a set. A diagnostic; the values are the FMU's either way.
    pub fn cached_reads(&self) -> u64 {
        self.cache.served()
    }

    /// The FMUs' messages since the last call (instantiation included).
    pub fn take_messages(&mut self) -> Messages {
        self.capture.take()
    }

    /// Where the FMUs' messages go as they arrive, besides being kept for `take_messages`:
    /// stderr, the program's `log` logger, or nowhere (the default).
    pub fn forward_messages(&mut self, to: Forward) {
        self.capture.set_forward(to);
    }
}

impl Drop for Execution {
    fn drop(&mut self) {
        // fmi2FreeInstance may log: the messages are this execution's, not the next one's
        self.instances.clear();
    }
}

fn check_step(h: f64) -> Result<()> {
    if !(h.is_finite() && h > 0.0) {
        return Err(Error::Limit(format!(
            "the communication step must be finite and > 0, got {h}"
        )));
    }
    Ok(())
}

/// Sets one variable of component `ci` to `value` (of its type).
fn set_value(fmus: &mut Instances<'_>, ci: usize, v: &Variable, value: &Value) -> Result<()> {
    fmus.set(ci, v.vr, value)
}

/// A communication point reached (after its exchange): the manipulators act (and if any set
/// something, the links are exchanged again), then the observers see it.
fn at_point(
    fmus: &mut Instances<'_>,
    system: &System,
    algorithm: &mut dyn Algorithm,
    manipulators: &mut [(ManipulatorId, Box<dyn Manipulator>)],
    observers: &mut [(ObserverId, Box<dyn Observer>)],
    time: f64,
    steps: u64,
) -> Result<()> {
    if !manipulators.is_empty() {
        let mut w = Writer {
            view: View {
                fmus: &mut *fmus,
                system: system.id,
            },
            links: &system.links,
            changed: false,
        };
        for (_, m) in manipulators.iter_mut() {
            m.at_point(time, steps, &mut w)
                .map_err(|e| observer_error(e).context(format!("manipulating at t = {time}")))?;
        }
        if w.changed {
            algorithm
                .exchange(fmus, time)
                .map_err(|e| e.context(format!("t = {time}, after the manipulators")))?;
        }
    }
    let mut point = Point {
        time,
        steps,
        view: View {
            fmus,
            system: system.id,
        },
    };
    for (_, o) in observers.iter_mut() {
        o.observe(&mut point)
            .map_err(|e| observer_error(e).context(format!("recording at t = {time}")))?;
    }
    Ok(())
}

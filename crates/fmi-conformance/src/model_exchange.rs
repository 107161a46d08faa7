//! The FMI 2.0 Model Exchange conformance suite (FMI 2.0.4 chapter 3; docs/fmi.md, "Model
//! Exchange"), for an FMU whose XML declares `ModelExchange`: the Model Exchange columns of the
//! state table, the vector sizes and pointers, the time rules, what may be set in which mode, FMU
//! state across the two interfaces, and the identities that tie Model Exchange to the model:
//! the state vector is the state variables, the derivatives are the derivative variables, and
//! integrating the right-hand side through the C ABI reproduces a Co-Simulation step.
//! `model_exchange_tests!(target())` expands to one `#[test]` per check. Model-agnostic: what
//! to probe comes from the variable table.

use super::harness::*;
use fmi_slave::description::{Causality, Fmi2Type, ModelDescription, Variability, Variable};
use fmi_slave::sys::*;

/// The ten Model Exchange entry points of an FMU.
#[derive(Clone, Copy)]
pub struct Api {
    /// `fmi2EnterEventMode`.
    pub enter_event_mode: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    /// `fmi2NewDiscreteStates`.
    pub new_discrete_states: unsafe extern "C" fn(fmi2Component, *mut fmi2EventInfo) -> fmi2Status,
    /// `fmi2EnterContinuousTimeMode`.
    pub enter_continuous_time_mode: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    /// `fmi2CompletedIntegratorStep`.
    pub completed_integrator_step: unsafe extern "C" fn(
        fmi2Component,
        fmi2Boolean,
        *mut fmi2Boolean,
        *mut fmi2Boolean,
    ) -> fmi2Status,
    /// `fmi2SetTime`.
    pub set_time: unsafe extern "C" fn(fmi2Component, fmi2Real) -> fmi2Status,
    /// `fmi2SetContinuousStates`.
    pub set_continuous_states:
        unsafe extern "C" fn(fmi2Component, *const fmi2Real, usize) -> fmi2Status,
    /// `fmi2GetEventIndicators`.
    pub get_event_indicators:
        unsafe extern "C" fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status,
    /// `fmi2GetContinuousStates`.
    pub get_continuous_states:
        unsafe extern "C" fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status,
    /// `fmi2GetDerivatives`.
    pub get_derivatives: unsafe extern "C" fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status,
    /// `fmi2GetNominalsOfContinuousStates`.
    pub get_nominals: unsafe extern "C" fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status,
}

/// `fmi2_me_api!(crate)`: the Model Exchange entry points of an FMU crate linked into the test
/// binary.
#[macro_export]
macro_rules! fmi2_me_api {
    ($c:ident) => {
        $crate::model_exchange::Api {
            enter_event_mode: $c::fmi2EnterEventMode,
            new_discrete_states: $c::fmi2NewDiscreteStates,
            enter_continuous_time_mode: $c::fmi2EnterContinuousTimeMode,
            completed_integrator_step: $c::fmi2CompletedIntegratorStep,
            set_time: $c::fmi2SetTime,
            set_continuous_states: $c::fmi2SetContinuousStates,
            get_event_indicators: $c::fmi2GetEventIndicators,
            get_continuous_states: $c::fmi2GetContinuousStates,
            get_derivatives: $c::fmi2GetDerivatives,
            get_nominals: $c::fmi2GetNominalsOfContinuousStates,
        }
    };
}

/// The FMU under test: its common and Co-Simulation entry points, its Model Exchange ones and
/// its variable table.
#[derive(Clone, Copy)]
pub struct Target {
    /// The common and Co-Simulation entry points.
    pub api: Fmi2Api,
    /// The Model Exchange entry points.
    pub me: Api,
    /// Its variable table (declaring Model Exchange).
    pub description: ModelDescription,
}

/// A Model Exchange instance (logging off) and its Model Exchange entry points.
pub struct Instance {
    /// The instance (its common functions, its log; freed on drop).
    pub s: crate::Instance,
    me: Api,
    nx: usize,
}

impl Instance {
    /// A Model Exchange instance (logging off) of the FMU behind `api` and `me`, with `nx`
    /// states; panics with the FMU's messages if fmi2Instantiate returns NULL.
    pub fn instantiate(api: Fmi2Api, me: Api, name: &str, guid: &str, nx: usize) -> Instance {
        let (s, log) =
            crate::Instance::try_new_as(api, name, guid, false, fmi2Type_fmi2ModelExchange);
        let s =
            s.unwrap_or_else(|| panic!("fmi2Instantiate(ModelExchange) failed:\n{}", log.dump()));
        Instance { s, me, nx }
    }
}

impl Target {
    /// A Model Exchange instance named `name`.
    pub fn instance(&self, name: &str) -> Instance {
        Instance::instantiate(
            self.api,
            self.me,
            name,
            self.description.guid,
            self.description.continuous_states.len(),
        )
    }

    /// A Model Exchange instance initialised at t = 0, in continuousTimeMode.
    pub fn running(&self, name: &str) -> Instance {
        let m = self.instance(name);
        m.start(0.0);
        m
    }

    /// Sets every continuous Real input to 0.1 (inside its min/max), so that a model at rest
    /// at its start values moves: what the checks that integrate compare.
    fn drive(&self, s: &crate::Instance) {
        for v in self.description.variables.iter().filter(|v| {
            v.ty == Fmi2Type::Real
                && v.causality == Causality::Input
                && v.variability == Variability::Continuous
        }) {
            let x = 0.1_f64.clamp(v.min.unwrap_or(f64::MIN), v.max.unwrap_or(f64::MAX));
            assert_eq!(s.set_real(v.vr, x), OK, "{}: {}", v.name, s.log.dump());
        }
    }

    /// One value reference per continuous state (its own, or its derivative's), in order.
    fn vrs(&self, f: impl Fn(&fmi_slave::description::ContinuousState) -> u32) -> Vec<u32> {
        self.description.continuous_states.iter().map(f).collect()
    }

    fn variable(&self, vr: u32) -> &'static Variable {
        self.description
            .variable(Fmi2Type::Real, vr)
            .expect("a state of the table is a Real of the table")
    }
}

impl Instance {
    /// The standard's start (FMI 2.0.4 section 3.2.3) at `t0`: fmi2SetupExperiment, the
    /// initialisation, the event update (which must need no second round), continuousTimeMode.
    pub fn start(&self, t0: f64) {
        assert_eq!(self.s.setup(t0), OK);
        assert_eq!(self.s.enter_init(), OK);
        assert_eq!(self.s.exit_init(), OK, "{}", self.s.log.dump());
        let info = self.new_discrete_states().expect("fmi2NewDiscreteStates");
        assert_eq!(info.newDiscreteStatesNeeded, 0);
        assert_eq!(self.enter_ctm(), OK);
    }

    /// fmi2EnterEventMode.
    pub fn enter_event_mode(&self) -> fmi2Status {
        // SAFETY: `self.s.c` is a live instance of these entry points (freed only when `s` drops).
        unsafe { (self.me.enter_event_mode)(self.s.c) }
    }
    /// fmi2NewDiscreteStates.
    pub fn new_discrete_states(&self) -> Result<fmi2EventInfo, fmi2Status> {
        let mut info = fmi2EventInfo {
            newDiscreteStatesNeeded: 7,
            terminateSimulation: 7,
            nominalsOfContinuousStatesChanged: 7,
            valuesOfContinuousStatesChanged: 7,
            nextEventTimeDefined: 7,
            nextEventTime: f64::NAN,
        };
        // SAFETY: a live instance; `info` is a writable fmi2EventInfo.
        match unsafe { (self.me.new_discrete_states)(self.s.c, &mut info) } {
            OK => Ok(info),
            st => Err(st),
        }
    }
    /// fmi2EnterContinuousTimeMode.
    pub fn enter_ctm(&self) -> fmi2Status {
        // SAFETY: a live instance.
        unsafe { (self.me.enter_continuous_time_mode)(self.s.c) }
    }
    /// fmi2CompletedIntegratorStep: status, enterEventMode, terminateSimulation.
    pub fn completed_step(&self) -> (fmi2Status, fmi2Boolean, fmi2Boolean) {
        let (mut enter, mut terminate) = (7, 7);
        // SAFETY: a live instance; both flags writable.
        let st =
            unsafe { (self.me.completed_integrator_step)(self.s.c, 1, &mut enter, &mut terminate) };
        (st, enter, terminate)
    }
    /// fmi2SetTime.
    pub fn set_time(&self, t: f64) -> fmi2Status {
        // SAFETY: a live instance.
        unsafe { (self.me.set_time)(self.s.c, t) }
    }
    /// fmi2SetContinuousStates with `x` (any length).
    pub fn set_x(&self, x: &[f64]) -> fmi2Status {
        // SAFETY: a live instance; `x` holds x.len() elements.
        unsafe { (self.me.set_continuous_states)(self.s.c, x.as_ptr(), x.len()) }
    }
    /// One explicit Euler step of `h` from `t` through the C ABI (set time, derivatives, set
    /// states, completed integrator step).
    pub fn euler_step(&self, t: f64, h: f64) {
        let x = self.x().expect("fmi2GetContinuousStates");
        let dx = self.dx().expect("fmi2GetDerivatives");
        let next: Vec<f64> = x.iter().zip(&dx).map(|(x, d)| x + h * d).collect();
        assert_eq!(self.set_time(t + h), OK, "{}", self.s.log.dump());
        assert_eq!(self.set_x(&next), OK, "{}", self.s.log.dump());
        assert_eq!(self.completed_step().0, OK, "{}", self.s.log.dump());
    }

    fn vector(
        &self,
        f: unsafe extern "C" fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status,
        n: usize,
    ) -> Result<Vec<f64>, fmi2Status> {
        let mut v = vec![f64::NAN; n];
        // SAFETY: a live instance; `v` holds n writable elements.
        match unsafe { f(self.s.c, v.as_mut_ptr(), n) } {
            OK => Ok(v),
            st => Err(st),
        }
    }
    /// fmi2GetContinuousStates.
    pub fn x(&self) -> Result<Vec<f64>, fmi2Status> {
        self.vector(self.me.get_continuous_states, self.nx)
    }
    /// fmi2GetDerivatives.
    pub fn dx(&self) -> Result<Vec<f64>, fmi2Status> {
        self.vector(self.me.get_derivatives, self.nx)
    }
    /// fmi2GetNominalsOfContinuousStates.
    pub fn nominals(&self) -> Result<Vec<f64>, fmi2Status> {
        self.vector(self.me.get_nominals, self.nx)
    }
}

/// Conformance check: the Model Exchange columns of the state table through the C ABI: a
/// function called outside its states is an error naming the state, and the standard's
/// sequence (FMI 2.0.4 section 3.2.3) runs from instantiated to terminated and back by reset.
pub fn model_exchange_state_table(t: &Target) {
    let m = t.instance("me-table");
    let s = &m.s;
    // instantiated: nominals yes; states, derivatives, mode changes no
    assert!(m.nominals().is_ok(), "{}", s.log.dump());
    assert_error_logged(
        s,
        m.dx().unwrap_err(),
        &["fmi2GetDerivatives", "state instantiated"],
    );
    assert_eq!(s.reset(), OK);
    assert_error_logged(
        s,
        m.enter_event_mode(),
        &["fmi2EnterEventMode", "state instantiated"],
    );
    assert_eq!(s.reset(), OK);
    assert_eq!(s.setup(0.0), OK);
    assert_eq!(s.enter_init(), OK);
    // initializationMode: states and derivatives readable, no mode change but exit
    let x0 = m
        .x()
        .expect("fmi2GetContinuousStates in initializationMode");
    assert!(m.dx().is_ok(), "{}", s.log.dump());
    assert_error_logged(
        s,
        m.enter_ctm(),
        &["fmi2EnterContinuousTimeMode", "state initializationMode"],
    );
    assert_eq!(s.reset(), OK);
    assert_eq!(s.setup(0.0), OK);
    assert_eq!(s.enter_init(), OK);
    assert_eq!(s.exit_init(), OK);
    // eventMode (straight after initialisation): no integrator calls
    assert_error_logged(
        s,
        m.set_x(&x0),
        &["fmi2SetContinuousStates", "state eventMode"],
    );
    let m = t.running("me-table-2");
    let s = &m.s;
    // the event update reports nothing to do; continuousTimeMode: no event update
    assert_error_logged(
        s,
        m.new_discrete_states().unwrap_err(),
        &["fmi2NewDiscreteStates", "state continuousTimeMode"],
    );
    let m = t.running("me-table-3");
    let s = &m.s;
    assert_eq!(m.set_time(0.001), OK);
    let x = m.x().unwrap();
    assert_eq!(m.set_x(&x), OK);
    assert_eq!(m.completed_step(), (OK, 0, 0), "{}", s.log.dump());
    // an event: eventMode again, the update reports nothing, back to continuous time
    assert_eq!(m.enter_event_mode(), OK);
    let info = m.new_discrete_states().unwrap();
    assert_eq!(
        (
            info.newDiscreteStatesNeeded,
            info.terminateSimulation,
            info.nominalsOfContinuousStatesChanged,
            info.valuesOfContinuousStatesChanged,
            info.nextEventTimeDefined
        ),
        (0, 0, 0, 0, 0)
    );
    assert_error_logged(
        s,
        m.completed_step().0,
        &["fmi2CompletedIntegratorStep", "state eventMode"],
    );
    let m = t.running("me-table-4");
    let s = &m.s;
    assert_error_logged(s, m.set_time(f64::NAN), &["fmi2SetTime", "finite"]);
    let m = t.running("me-table-5");
    let s = &m.s;
    assert_eq!(s.terminate(), OK);
    // terminated: the final values stay readable; integrator calls are over
    assert_eq!(m.x().unwrap(), x0, "the states at the start");
    assert!(m.dx().is_ok());
    assert_error_logged(s, m.set_time(0.1), &["fmi2SetTime", "state terminated"]);
    assert_eq!(s.reset(), OK);
    assert_error_logged(
        s,
        m.x().unwrap_err(),
        &["fmi2GetContinuousStates", "state instantiated"],
    );
}

/// Conformance check: an instance runs the functions of the interface it was made for only:
/// fmi2DoStep on a Model Exchange instance and fmi2GetDerivatives on a Co-Simulation one are
/// errors naming why.
pub fn each_instance_serves_its_own_interface(t: &Target) {
    let m = t.running("me-doStep");
    assert_error_logged(
        &m.s,
        m.s.do_step(0.0, 0.001),
        &["fmi2DoStep", "instantiated for Model Exchange"],
    );
    let cs = crate::Instance::new(t.api, "cs-derivatives", t.description.guid);
    cs.initialize();
    let nx = t.description.continuous_states.len();
    let mut v = vec![0.0; nx];
    // SAFETY: a live Co-Simulation instance of the same library; `v` holds nx elements.
    let st = unsafe { (t.me.get_derivatives)(cs.c, v.as_mut_ptr(), nx) };
    assert_error_logged(
        &cs,
        st,
        &["fmi2GetDerivatives", "instantiated for Co-Simulation"],
    );
}

/// Conformance check: the vector arguments: a wrong nx names the count the model has, NULL
/// with n > 0 is an error, event indicators take ni = 0 only, a non-finite state is refused
/// naming the state, and the nominals are finite and positive.
pub fn vectors_are_checked(t: &Target) {
    let nx = t.description.continuous_states.len();
    let m = t.running("me-vectors");
    let s = &m.s;
    let nominals = m.nominals().unwrap();
    assert!(
        nominals.iter().all(|x| x.is_finite() && *x > 0.0),
        "{nominals:?}"
    );
    let x = m.x().unwrap();
    let count = format!("has {nx} continuous states");
    assert_error_logged(
        s,
        m.set_x(&x[..nx - 1]),
        &["fmi2SetContinuousStates", &count],
    );
    let m = t.running("me-vectors-2");
    let s = &m.s;
    assert_error_logged(
        s,
        m.vector(m.me.get_derivatives, nx + 1).unwrap_err(),
        &["fmi2GetDerivatives", &count],
    );
    let m = t.running("me-vectors-3");
    let s = &m.s;
    // SAFETY: a live instance; NULL with nx > 0 is what is probed.
    let st = unsafe { (m.me.get_continuous_states)(s.c, std::ptr::null_mut(), nx) };
    assert_error_logged(s, st, &["fmi2GetContinuousStates", "NULL"]);
    let m = t.running("me-vectors-4");
    let s = &m.s;
    // SAFETY: a live instance; ni = 0 with NULL is a valid call.
    let st = unsafe { (m.me.get_event_indicators)(s.c, std::ptr::null_mut(), 0) };
    assert_eq!(st, OK);
    let mut z = [0.0];
    // SAFETY: a live instance; `z` holds one element.
    let st = unsafe { (m.me.get_event_indicators)(s.c, z.as_mut_ptr(), 1) };
    assert_error_logged(
        s,
        st,
        &["fmi2GetEventIndicators", "numberOfEventIndicators = 0"],
    );
    let m = t.running("me-vectors-5");
    let s = &m.s;
    let mut bad = x.clone();
    bad[nx - 1] = f64::NAN;
    let name = t
        .variable(t.description.continuous_states[nx - 1].state)
        .name;
    assert_error_logged(
        s,
        m.set_x(&bad),
        &["fmi2SetContinuousStates", "not finite", name],
    );
    let m = t.running("me-vectors-6");
    let (mut enter, mut terminate) = (0, 0);
    // SAFETY: a live instance; one flag NULL is what is probed.
    let st =
        unsafe { (m.me.completed_integrator_step)(m.s.c, 1, std::ptr::null_mut(), &mut terminate) };
    assert_error_logged(&m.s, st, &["fmi2CompletedIntegratorStep", "NULL"]);
    let m = t.running("me-vectors-7");
    // SAFETY: a live instance; `enter` writable, the other flag NULL.
    let st =
        unsafe { (m.me.completed_integrator_step)(m.s.c, 1, &mut enter, std::ptr::null_mut()) };
    assert_error_logged(&m.s, st, &["fmi2CompletedIntegratorStep", "NULL"]);
}

/// Conformance check: the state vector is the state variables and the derivatives are the
/// derivative variables (ModelStructure/Derivatives), in every mode where both are readable.
pub fn states_and_derivatives_are_their_variables(t: &Target) {
    let states = t.vrs(|s| s.state);
    let derivatives = t.vrs(|s| s.derivative);
    let m = t.instance("me-variables");
    assert_eq!(m.s.setup(0.0), OK);
    assert_eq!(m.s.enter_init(), OK);
    let check = |m: &Instance, when: &str| {
        assert_eq!(m.x().unwrap(), m.s.get_reals(&states), "states, {when}");
        assert_eq!(
            m.dx().unwrap(),
            m.s.get_reals(&derivatives),
            "derivatives, {when}"
        );
    };
    check(&m, "initializationMode");
    let m = t.running("me-variables-2");
    t.drive(&m.s);
    check(&m, "continuousTimeMode at the start");
    let x: Vec<f64> = m.x().unwrap();
    let dx = m.dx().unwrap();
    let moved: Vec<f64> = x.iter().zip(&dx).map(|(x, d)| x + 1e-3 * d).collect();
    assert_eq!(m.set_x(&moved), OK);
    check(&m, "after fmi2SetContinuousStates");
    // setting what was read back changes nothing
    let back = m.x().unwrap();
    assert_eq!(m.set_x(&back), OK);
    assert_eq!(m.x().unwrap(), back);
}

/// The right-hand side through the C ABI, integrated by classic RK4 from `t0` over `n` steps
/// of `h` with the inputs held (set_time before each evaluation, as an integrator does), a
/// completed integrator step after every `every` steps (OK or, for something the model
/// logged, Warning). Returns the final states.
pub fn rk4(m: &Instance, t0: f64, h: f64, n: usize, every: usize) -> Vec<f64> {
    let mut x = m.x().unwrap();
    let f = |t: f64, x: &[f64]| {
        assert_eq!(m.set_time(t), OK, "{}", m.s.log.dump());
        assert_eq!(m.set_x(x), OK, "{}", m.s.log.dump());
        m.dx().unwrap()
    };
    let axpy = |x: &[f64], a: f64, k: &[f64]| -> Vec<f64> {
        x.iter().zip(k).map(|(x, k)| x + a * k).collect()
    };
    for i in 0..n {
        let t = t0 + i as f64 * h;
        let k1 = f(t, &x);
        let k2 = f(t + h / 2.0, &axpy(&x, h / 2.0, &k1));
        let k3 = f(t + h / 2.0, &axpy(&x, h / 2.0, &k2));
        let k4 = f(t + h, &axpy(&x, h, &k3));
        for j in 0..x.len() {
            x[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
        assert_eq!(m.set_time(t + h), OK);
        assert_eq!(m.set_x(&x), OK);
        if (i + 1) % every.max(1) == 0 {
            let (st, enter, terminate) = m.completed_step();
            assert!(st == OK || st == WARNING, "{}", m.s.log.dump());
            assert_eq!((enter, terminate), (0, 0));
        }
    }
    x
}

/// Conformance check: integrating the Model Exchange right-hand side (RK4 through the C ABI,
/// 1000 steps over 10 ms) gives the states a Co-Simulation step of 10 ms gives, to 1e-9 of each
/// state's nominal and magnitude: the two interfaces run one model.
pub fn integrating_the_derivatives_reproduces_a_co_simulation_step(t: &Target) {
    let states = t.vrs(|s| s.state);
    let m = t.running("me-rk4");
    t.drive(&m.s);
    let x0 = m.x().unwrap();
    let nominals = m.nominals().unwrap();
    let me = rk4(&m, 0.0, 1e-5, 1000, 1);
    assert_ne!(me, x0, "the inputs move the model");
    let cs = crate::Instance::new(t.api, "cs-step", t.description.guid);
    cs.initialize();
    t.drive(&cs);
    assert_eq!(cs.do_step(0.0, 0.01), OK, "{}", cs.log.dump());
    let cs = cs.get_reals(&states);
    for (k, &vr) in states.iter().enumerate() {
        let scale = nominals[k].max(cs[k].abs());
        assert!(
            (me[k] - cs[k]).abs() <= 1e-9 * scale,
            "{}: Model Exchange {} vs Co-Simulation {}",
            t.variable(vr).name,
            me[k],
            cs[k]
        );
    }
}

/// Conformance check: what may be set in which mode (FMI 2.0.4 section 3.2.3, conditions 4 and
/// 5): in continuousTimeMode only continuous inputs, in eventMode inputs and tunable
/// parameters; a fixed parameter never after initialisation. And fmi2SetTime may not go before
/// the last event.
pub fn what_may_be_set_depends_on_the_mode(t: &Target) {
    let find = |f: &dyn Fn(&Variable) -> bool| t.description.variables.iter().find(|v| f(v));
    let input = find(&|v| {
        v.ty == Fmi2Type::Real
            && v.causality == Causality::Input
            && v.variability == Variability::Continuous
    })
    .expect("a continuous Real input");
    let start = |v: &Variable| match v.start {
        fmi_slave::description::Start::Real(x) => x,
        _ => 0.0,
    };
    let m = t.running("me-set");
    assert_eq!(
        m.s.set_real(input.vr, start(input)),
        OK,
        "{}",
        m.s.log.dump()
    );
    if let Some(tunable) = find(&|v| {
        v.ty == Fmi2Type::Real
            && v.causality == Causality::Parameter
            && v.variability == Variability::Tunable
    }) {
        assert_error_logged(
            &m.s,
            m.s.set_real(tunable.vr, start(tunable)),
            &[tunable.name, "continuousTimeMode"],
        );
        let m = t.running("me-set-2");
        assert_eq!(m.enter_event_mode(), OK);
        assert_eq!(
            m.s.set_real(tunable.vr, start(tunable)),
            OK,
            "{}",
            m.s.log.dump()
        );
    }
    if let Some(fixed) = find(&|v| {
        v.ty == Fmi2Type::Real
            && v.causality == Causality::Parameter
            && v.variability == Variability::Fixed
    }) {
        let m = t.running("me-set-3");
        assert_eq!(m.enter_event_mode(), OK);
        assert_error_logged(
            &m.s,
            m.s.set_real(fixed.vr, start(fixed)),
            &[fixed.name, "after initialization"],
        );
    }
    if let Some(int) = find(&|v| v.ty == Fmi2Type::Integer && v.causality == Causality::Parameter) {
        let m = t.running("me-set-4");
        let x = match int.start {
            fmi_slave::description::Start::Integer(x) => x,
            _ => 0,
        };
        // fmi2SetInteger is not in continuousTimeMode's row at all
        assert_error_logged(
            &m.s,
            m.s.set_integer(int.vr, x),
            &["fmi2SetInteger", "state continuousTimeMode"],
        );
    }
    // time: forward, back within the interval, not before the last event
    let m = t.running("me-time");
    assert_eq!(m.set_time(0.5), OK);
    assert_eq!(m.set_time(0.25), OK);
    assert_eq!(m.enter_event_mode(), OK);
    assert!(m.new_discrete_states().is_ok());
    assert_eq!(m.enter_ctm(), OK);
    assert_error_logged(
        &m.s,
        m.set_time(0.1),
        &["fmi2SetTime", "before the last event at 0.25"],
    );
    let m = t.running("me-time-2");
    assert_eq!(m.enter_event_mode(), OK);
    assert!(m.new_discrete_states().is_ok());
    assert_eq!(m.enter_ctm(), OK);
    assert_eq!(
        m.set_time(0.3),
        OK,
        "forward after an event: {}",
        m.s.log.dump()
    );
    // the tolerance is relative to the event's time (1e-9): on a clock at 1e6 s, 0.5 ms before
    // the event is the event, 2 ms before is not
    let m = t.instance("me-time-3");
    m.start(1e6);
    assert_eq!(m.set_time(1e6 - 5e-4), OK, "{}", m.s.log.dump());
    assert_error_logged(
        &m.s,
        m.set_time(1e6 - 2e-3),
        &["fmi2SetTime", "before the last event"],
    );
}

/// Conformance check: an FMU state taken in continuousTimeMode restores a Model Exchange
/// instance bit for bit (by set and by deserialize) and is refused by a Co-Simulation one, and
/// a Co-Simulation state taken between steps is refused by a Model Exchange instance.
pub fn fmu_states_stay_with_their_interface(t: &Target) {
    if !t.description.can_get_and_set_fmu_state {
        return;
    }
    let m = t.running("me-state");
    t.drive(&m.s);
    let _ = rk4(&m, 0.0, 1e-4, 10, 1);
    let st = m.s.get_state().unwrap();
    let saved = (m.x().unwrap(), m.dx().unwrap());
    let bytes = m.s.serialize(st);
    let _ = rk4(&m, 1e-3, 1e-4, 10, 1);
    assert_ne!(m.x().unwrap(), saved.0);
    assert_eq!(m.s.set_state(st), OK, "{}", m.s.log.dump());
    assert_eq!((m.x().unwrap(), m.dx().unwrap()), saved);
    let other = t.running("me-state-2");
    let mut st2 = std::ptr::null_mut();
    assert_eq!(other.s.deserialize(&bytes, &mut st2), OK);
    assert_eq!(other.s.set_state(st2), OK, "{}", other.s.log.dump());
    assert_eq!((other.x().unwrap(), other.dx().unwrap()), saved);
    // the continuation is the same: time went back to the state's (1 ms)
    assert_eq!(other.set_time(1e-3), OK);
    let cs = crate::Instance::new(t.api, "cs-state", t.description.guid);
    cs.initialize();
    assert_error_logged(
        &cs,
        cs.set_state(st),
        &["FMU state was taken in state continuousTimeMode"],
    );
    assert_eq!(cs.reset(), OK);
    cs.initialize();
    assert_eq!(cs.do_step(0.0, 0.001), OK);
    let mut cs_state = cs.get_state().unwrap();
    let m = t.running("me-state-3");
    assert_error_logged(
        &m.s,
        m.s.set_state(cs_state),
        &["FMU state was taken in state stepComplete"],
    );
    let mut st = st;
    assert_eq!(m.s.free_state(&mut st), OK);
    assert_eq!(m.s.free_state(&mut st2), OK);
    assert_eq!(cs.free_state(&mut cs_state), OK);
}

/// One call of the random sequences below.
#[derive(Clone, Debug)]
enum MeOp {
    Setup(f64),
    Enter,
    Exit,
    NewDiscreteStates,
    EnterCtm,
    EnterEventMode,
    SetTime(f64),
    /// The current states with entry `.0` (modulo nx) replaced by `.1`, given with `.2` more
    /// or fewer elements.
    SetStates(usize, f64, i8),
    GetStates(i8),
    GetDerivatives(i8),
    GetNominals,
    EventIndicators(usize),
    CompletedStep,
    SetReal(usize, f64),
    GetReal(usize),
    Terminate,
    Reset,
    GetSetFreeState,
    DoStep,
}

fn me_op() -> impl proptest::strategy::Strategy<Value = MeOp> {
    use super::suite::fuzz_value as value;
    use proptest::prelude::*;
    let size = || prop_oneof![Just(0i8), Just(0i8), Just(0i8), Just(-1i8), Just(1i8)];
    prop_oneof![
        value().prop_map(MeOp::Setup),
        Just(MeOp::Enter),
        Just(MeOp::Exit),
        Just(MeOp::NewDiscreteStates),
        Just(MeOp::EnterCtm),
        Just(MeOp::EnterEventMode),
        prop_oneof![value(), 0.0..1.0f64].prop_map(MeOp::SetTime),
        (any::<usize>(), value(), size()).prop_map(|(i, x, d)| MeOp::SetStates(i, x, d)),
        size().prop_map(MeOp::GetStates),
        size().prop_map(MeOp::GetDerivatives),
        Just(MeOp::GetNominals),
        prop_oneof![Just(0usize), Just(1usize), Just(1000usize)].prop_map(MeOp::EventIndicators),
        Just(MeOp::CompletedStep),
        (any::<usize>(), value()).prop_map(|(i, x)| MeOp::SetReal(i, x)),
        any::<usize>().prop_map(MeOp::GetReal),
        Just(MeOp::Terminate),
        Just(MeOp::Reset),
        Just(MeOp::GetSetFreeState),
        Just(MeOp::DoStep),
    ]
}

fn me_apply(
    t: &Target,
    m: &Instance,
    op: &MeOp,
) -> Result<(), proptest::test_runner::TestCaseError> {
    use proptest::prelude::*;
    let started = std::time::Instant::now();
    let nx = m.nx;
    let sized = |d: i8| (nx as isize + d as isize).max(0) as usize;
    let finite = |r: Result<Vec<f64>, fmi2Status>, what: &str| match r {
        Ok(v) => {
            prop_assert!(
                v.iter().all(|x| x.is_finite()),
                "{what} returned OK with {v:?}"
            );
            Ok(OK)
        }
        Err(st) => Ok(st),
    };
    let reals: Vec<u32> = t
        .description
        .variables
        .iter()
        .filter(|v| v.ty == Fmi2Type::Real)
        .map(|v| v.vr)
        .collect();
    let status = match op {
        // SAFETY: a live instance.
        MeOp::Setup(t0) => unsafe { (m.s.api.setup_experiment)(m.s.c, 0, 0.0, *t0, 0, 0.0) },
        MeOp::Enter => m.s.enter_init(),
        MeOp::Exit => m.s.exit_init(),
        MeOp::NewDiscreteStates => m.new_discrete_states().map_or_else(|st| st, |_| OK),
        MeOp::EnterCtm => m.enter_ctm(),
        MeOp::EnterEventMode => m.enter_event_mode(),
        MeOp::SetTime(time) => m.set_time(*time),
        MeOp::SetStates(i, x, d) => {
            let mut v = m.x().unwrap_or_else(|_| vec![0.0; nx]);
            v[*i % nx] = *x;
            v.resize(sized(*d), 0.0);
            m.set_x(&v)
        }
        MeOp::GetStates(d) => finite(m.vector(m.me.get_continuous_states, sized(*d)), "x")?,
        MeOp::GetDerivatives(d) => finite(m.vector(m.me.get_derivatives, sized(*d)), "dx")?,
        MeOp::GetNominals => finite(m.nominals(), "nominals")?,
        MeOp::EventIndicators(ni) => {
            let mut z = vec![0.0; *ni];
            // SAFETY: a live instance; `z` holds ni elements.
            unsafe { (m.me.get_event_indicators)(m.s.c, z.as_mut_ptr(), *ni) }
        }
        MeOp::CompletedStep => {
            let (st, enter, terminate) = m.completed_step();
            if st == OK {
                prop_assert!(enter == 0 && terminate == 0);
            }
            st
        }
        MeOp::SetReal(i, x) => m.s.set_real(reals[i % reals.len()], *x),
        MeOp::GetReal(i) => match m.s.get_real(reals[i % reals.len()]) {
            Ok(x) => {
                prop_assert!(x.is_finite(), "fmi2GetReal returned OK with {x}");
                OK
            }
            Err(st) => st,
        },
        MeOp::Terminate => m.s.terminate(),
        MeOp::Reset => m.s.reset(),
        MeOp::GetSetFreeState => match m.s.get_state() {
            Ok(mut st) => {
                let r = m.s.set_state(st);
                m.s.free_state(&mut st);
                r
            }
            Err(e) => e,
        },
        MeOp::DoStep => {
            let st = m.s.do_step(0.0, 0.001);
            prop_assert_ne!(st, OK, "fmi2DoStep on a Model Exchange instance");
            st
        }
    };
    prop_assert!(
        (OK..=fmi2Status_fmi2Pending).contains(&status),
        "{op:?} returned status {status}"
    );
    prop_assert!(
        started.elapsed() < std::time::Duration::from_secs(10),
        "{op:?} took {:?}",
        started.elapsed()
    );
    Ok(())
}

/// Conformance check: random Model Exchange call sequences over the C ABI (200 sequences of up
/// to 40 calls: any order, hostile times, states and values, wrong vector sizes) return defined
/// statuses in bounded time, an fmi2OK carries finite numbers, and fmi2Reset then gives an
/// instance that runs the standard sequence.
pub fn random_model_exchange_sequences_end_in_defined_states(t: &Target) {
    use proptest::prelude::*;
    use proptest::test_runner::{Config, TestRunner};
    let mut runner = TestRunner::new(Config {
        cases: 200,
        failure_persistence: None,
        ..Config::default()
    });
    runner
        .run(&proptest::collection::vec(me_op(), 1..40), |ops| {
            let m = t.instance("me-fuzz");
            for op in &ops {
                me_apply(t, &m, op)?;
            }
            prop_assert_eq!(m.s.reset(), OK, "{}", m.s.log.dump());
            prop_assert_eq!(m.s.setup(0.0), OK);
            prop_assert_eq!(m.s.enter_init(), OK);
            prop_assert_eq!(m.s.exit_init(), OK, "{}", m.s.log.dump());
            prop_assert!(m.new_discrete_states().is_ok());
            prop_assert_eq!(m.enter_ctm(), OK);
            m.euler_step(0.0, 1e-4);
            for e in m.s.log.entries() {
                prop_assert_eq!(&e.format, "%s");
            }
            Ok(())
        })
        .unwrap_or_else(|e| panic!("{e}"));
}

/// `model_exchange_tests!(target())`: one `#[test]` per Model Exchange check.
#[macro_export]
macro_rules! model_exchange_tests {
    ($target:expr) => {
        $crate::model_exchange_tests!(@each $target;
            model_exchange_state_table each_instance_serves_its_own_interface
            vectors_are_checked states_and_derivatives_are_their_variables
            integrating_the_derivatives_reproduces_a_co_simulation_step
            what_may_be_set_depends_on_the_mode fmu_states_stay_with_their_interface
            random_model_exchange_sequences_end_in_defined_states);
    };
    (@each $target:expr; $($check:ident)*) => {
        $(
            #[test]
            fn $check() {
                $crate::model_exchange::$check(&$target);
            }
        )*
    };
}

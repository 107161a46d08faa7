//! Systems built in code: the paper's system put together from its two FMUs with the
//! parameters of its SSP runs bit for bit like the SSP; every connection and parameter error
//! names the variable at fault; a model in Rust (a gain with direct feedthrough, the engine's
//! `Signal`) takes part like an FMU, in the feedthrough order and in the algebraic-loop check.

use cosim_engine::{
    Error, Execution, MessageLog, Model, ModelDescription, Output, Recorder, Signal, Slave,
    SlaveResult, System, SystemBuilder, Table, Value, VarType, Variable,
};
use std::sync::Arc;
use test_support::{packed_fmu, packed_ssp};

const OUTPUTS: [&str; 8] = [
    "theta1", "theta2", "dtheta1", "dtheta2", "q1", "q2", "dq1", "dq2",
];

/// The paper's loop in code: plant and controller, measured outputs to the controller, the
/// torques back, the parameters of `like` (the packed system's .ssv values) set by name.
fn paper_in_code(like: &System) -> SystemBuilder {
    let mut b = SystemBuilder::new("paper");
    b.add_fmu("plant", &packed_fmu("RigidFlexibleArm"))
        .unwrap()
        .add_fmu("controller", &packed_fmu("IFNTSMC"))
        .unwrap();
    for y in OUTPUTS {
        b.connect(&format!("plant.{y}"), &format!("controller.{y}"))
            .unwrap();
    }
    b.connect("controller.u1", "plant.u1")
        .unwrap()
        .connect("controller.u2", "plant.u2")
        .unwrap();
    for c in &like.components {
        for p in &c.parameters {
            b.set_parameter(&format!("{}.{}", c.name, p.variable.name), p.value.clone())
                .unwrap();
        }
    }
    b.step_size(0.002).stop_time(2.0);
    b
}

fn run(system: System, seconds: f64, recorded: &[&str]) -> Table {
    let mut exec = Execution::new(system, 0.002).unwrap();
    let names: Vec<String> = recorded.iter().map(|s| s.to_string()).collect();
    let rec = Recorder::new(exec.system(), &Output::Memory, Some(&names)).unwrap();
    let rec = exec.add_observer(rec);
    exec.simulate_until(seconds, 10_000).unwrap();
    exec.terminate().unwrap();
    exec.remove_observer::<Recorder>(rec)
        .and_then(Recorder::into_table)
        .unwrap()
}

fn bits(t: &Table, name: &str) -> Vec<u64> {
    t.column(name)
        .unwrap()
        .iter()
        .map(|x| x.to_bits())
        .collect()
}

#[test]
fn the_paper_system_built_in_code_runs_bit_for_bit_like_its_ssp() {
    let from_ssp = System::open(&packed_ssp("ifntsmc2")).unwrap();
    let in_code = paper_in_code(&from_ssp).build().unwrap();
    assert_eq!(in_code.links.len(), from_ssp.links.len());
    for (a, b) in in_code.links.iter().zip(&from_ssp.links) {
        assert_eq!((a.from, a.to, &a.label), (b.from, b.to, &b.label));
    }
    assert_eq!(in_code.origin(), "system paper (built in code)");
    let rec = ["plant.theta2", "plant.w_tip", "controller.u2"];
    let a = run(in_code, 1.0, &rec);
    let b = run(from_ssp, 1.0, &rec);
    for r in rec {
        assert_eq!(bits(&a, r), bits(&b, r), "{r}");
    }
}

fn fails(r: cosim_engine::Result<&mut SystemBuilder>, want: &[&str]) {
    let e = match r {
        Ok(_) => panic!("accepted; wanted {want:?}"),
        Err(e) => e.to_string(),
    };
    for w in want {
        assert!(e.contains(w), "{e:?} lacks {w:?}");
    }
}

#[test]
fn every_bad_connection_or_parameter_is_refused_by_name() {
    let mut b = SystemBuilder::new("bad");
    b.add_fmu("plant", &packed_fmu("RigidFlexibleArm"))
        .unwrap()
        .add_fmu("controller", &packed_fmu("IFNTSMC"))
        .unwrap();
    fails(
        b.add_fmu("plant", &packed_fmu("IFNTSMC")),
        &["component plant is added twice"],
    );
    fails(b.add_fmu("a.b", &packed_fmu("IFNTSMC")), &["without a dot"]);
    fails(
        b.add_fmu("missing", "no/such.fmu".as_ref()),
        &["component missing", "FMU file not found: no/such.fmu"],
    );
    fails(
        b.connect("plant.theta9", "controller.theta1"),
        &["unknown connector plant.theta9", "RigidFlexibleArm.fmu"],
    );
    fails(
        b.connect("robot.theta1", "controller.theta1"),
        &["unknown component robot"],
    );
    fails(
        b.connect("theta1", "controller.theta1"),
        &["not component.variable"],
    );
    fails(
        b.connect("plant.theta1", "controller.u1"),
        &[
            "plant.theta1 -> controller.u1",
            "causality output, not input",
        ],
    );
    fails(
        b.connect("controller.theta1", "plant.u1"),
        &["the start connector has causality input, not output"],
    );
    fails(
        b.connect("plant.validity_warning", "controller.theta1"),
        &["type mismatch (Boolean to Real)"],
    );
    fails(
        b.connect("plant.theta1", "controller.dtheta1"),
        &["unit mismatch (rad to rad/s)"],
    );
    b.connect("plant.theta1", "controller.theta1").unwrap();
    fails(
        b.connect("plant.theta2", "controller.theta1"),
        &[
            "input controller.theta1 is fed twice",
            "connect(plant.theta1, controller.theta1)",
        ],
    );
    fails(
        b.set_parameter("plant.theta1", Value::Real(1.0)),
        &["parameter theta1 targets plant.theta1, which has causality output"],
    );
    fails(
        b.set_parameter("plant.n_modes", Value::Real(1.0)),
        &["type mismatch with plant.n_modes (Integer)"],
    );
    fails(
        b.set_parameter("plant.nothing", Value::Real(1.0)),
        &["plant has no variable nothing"],
    );
    let e = b.step_size(-1.0).build().unwrap_err();
    assert!(
        matches!(&e, Error::System(m) if m.contains("step size must be finite and > 0")),
        "{e}"
    );
}

/// A test double in Rust: `y = k u` with direct feedthrough (its description says so).
struct Gain {
    description: ModelDescription,
    k: f64,
}

impl Gain {
    fn new(k: f64) -> Arc<Self> {
        let description = ModelDescription::new("Gain")
            .with(Variable::new("u", 0, VarType::Real, "input").with_unit("rad"))
            .unwrap()
            .with(Variable::new("y", 1, VarType::Real, "output").with_unit("rad"))
            .unwrap()
            .with_dependencies("y", &["u"])
            .unwrap();
        Arc::new(Gain { description, k })
    }
}

struct GainSlave {
    k: f64,
    u: f64,
}

impl Model for Gain {
    fn description(&self) -> &ModelDescription {
        &self.description
    }
    fn instantiate(&self, _: &str, log: &MessageLog) -> cosim_engine::Result<Box<dyn Slave>> {
        log.log(log::Level::Info, "", "gain instantiated");
        Ok(Box::new(GainSlave { k: self.k, u: 0.0 }))
    }
    fn source(&self) -> String {
        "gain".into()
    }
}

impl Slave for GainSlave {
    fn do_step(&mut self, _: f64, _: f64) -> SlaveResult {
        Ok(())
    }
    fn reset(&mut self) -> SlaveResult {
        self.u = 0.0;
        Ok(())
    }
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> SlaveResult {
        for (o, &vr) in out.iter_mut().zip(vrs) {
            *o = match vr {
                0 => self.u,
                1 => self.k * self.u,
                _ => return Err(format!("no Real {vr}")),
            };
        }
        Ok(())
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> SlaveResult {
        match vrs {
            [0] => {
                self.u = values[0];
                Ok(())
            }
            _ => Err(format!("only u can be set, not {vrs:?}")),
        }
    }
}

#[test]
fn models_in_rust_run_in_feedthrough_order_and_loops_are_refused() {
    // a chain added in the wrong order: the signal feeds g2 through g1
    let mut b = SystemBuilder::new("chain");
    b.add_model("g2", Gain::new(3.0))
        .unwrap()
        .add_model("g1", Gain::new(2.0))
        .unwrap()
        .add_model(
            "src",
            Arc::new(Signal::new("src", &["y"], |t, y| y[0] = t).unwrap()),
        )
        .unwrap();
    b.connect("g1.y", "g2.u")
        .unwrap()
        .connect("src.y", "g1.u")
        .unwrap();
    let system = b.build().unwrap();
    // src.y -> g1.u is taken before g1.y -> g2.u, so g2 sees this point's value
    assert_eq!(system.links[0].label, "src.y -> g1.u");
    let y = system.var::<f64>("g2.y").unwrap();
    let mut exec = Execution::new(system, 0.25).unwrap();
    exec.simulate_until(1.0, 10).unwrap();
    assert_eq!(exec.get(&y).unwrap(), 6.0, "3 * 2 * t at t = 1");
    let m = exec.take_messages().messages;
    assert_eq!(m.len(), 2, "{m:?}");
    assert!(m.iter().all(|m| m.text == "gain instantiated"));

    let mut b = SystemBuilder::new("loop");
    b.add_model("a", Gain::new(1.0))
        .unwrap()
        .add_model("b", Gain::new(1.0))
        .unwrap();
    b.connect("a.y", "b.u")
        .unwrap()
        .connect("b.y", "a.u")
        .unwrap();
    let e = b.build().unwrap_err();
    assert!(
        e.to_string()
            .contains("algebraic loop through direct feedthrough"),
        "{e}"
    );
}

#[test]
fn a_signal_feeding_an_input_is_its_start_value_and_its_value_at_every_point() {
    let from_ssp = System::open(&packed_ssp("ifntsmc2")).unwrap();
    // the reference yd2 = 0.3 from a Signal, against the same as a start value
    let mut b = paper_in_code(&from_ssp);
    b.add_model(
        "reference",
        Arc::new(Signal::new("reference", &["yd2"], |_, y| y[0] = 0.3).unwrap()),
    )
    .unwrap()
    .connect("reference.yd2", "controller.yd2")
    .unwrap();
    let fed = run(b.build().unwrap(), 0.5, &["plant.theta2"]);
    let mut b = paper_in_code(&from_ssp);
    b.set_parameter("controller.yd2", Value::Real(0.3)).unwrap();
    let set = run(b.build().unwrap(), 0.5, &["plant.theta2"]);
    assert_eq!(bits(&fed, "plant.theta2"), bits(&set, "plant.theta2"));
}

//! What the engine's tests share: its test FMU (`Tiny`, the slave layer's test model packed by
//! fmu-pack into `target/test-fmu/`: an integrator x' = k (u - x), y = gain x, integrated
//! exactly over each step, with an Integer, a Boolean and a String), systems over it written
//! as SSP text or built in code, and the exact solution the runs are checked against. Nothing
//! here knows the arm: the engine's tests need no FMU of the project.
#![allow(dead_code)] // each test binary uses a part

use cosim_engine::{
    AlgorithmKind, Causality, Execution, MessageLog, Model, ModelDescription, Output, Recorder,
    Slave, SlaveResult, System, SystemBuilder, Table, Value, VarType, Variable,
};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The communication step of every test system.
pub const H: f64 = 0.01;
/// The lead integrator's rate, input and label (`a` in the chain).
pub const K_A: f64 = 2.0;
pub const U_A: f64 = 1.0;
/// The lagging integrator's rate and gain (`b`).
pub const K_B: f64 = 5.0;
pub const GAIN_B: f64 = -0.5;

/// `target/test-fmu/Tiny.fmu` (FMI 2.0).
pub fn tiny() -> PathBuf {
    test_support::test_fmu("Tiny")
}

/// `target/test-fmu3/Tiny.fmu` (FMI 3.0).
pub fn tiny3() -> PathBuf {
    test_support::test_fmu3("Tiny")
}

/// One exact step of the test model: x(t + h) with u held.
pub fn tiny_step(x: f64, u: f64, k: f64, h: f64) -> f64 {
    u + (x - u) * (-k * h).exp()
}

fn connector(name: &str, kind: &str) -> String {
    format!(r#"<ssd:Connector name="{name}" kind="{kind}"><ssc:Real/></ssd:Connector>"#)
}

/// A system directory `chain`: `a` (u held at U_A, rate K_A, Integer order 2, label "lead")
/// feeding `b` (rate K_B, gain GAIN_B) through a.y -> b.u, the parameters in two .ssv files,
/// the archives `a_fmu` and `b_fmu` under resources/.
pub fn chain_dir(name: &str, a_fmu: &Path, b_fmu: &Path) -> PathBuf {
    let d = test_support::scratch_dir("engine-chain", name);
    std::fs::copy(a_fmu, d.join("resources/A.fmu")).unwrap();
    std::fs::copy(b_fmu, d.join("resources/B.fmu")).unwrap();
    let tiny = [
        connector("u", "input"),
        connector("x", "output"),
        connector("y", "output"),
    ]
    .join("");
    let ssd = format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" version="1.0" name="chain">
  <ssd:System name="chain">
    <ssd:Elements>
      <ssd:Component name="a" type="application/x-fmu-sharedlibrary" source="resources/A.fmu">
        <ssd:Connectors>{tiny}</ssd:Connectors>
        <ssd:ParameterBindings><ssd:ParameterBinding source="resources/a.ssv"/></ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="b" type="application/x-fmu-sharedlibrary" source="resources/B.fmu">
        <ssd:Connectors>{tiny}</ssd:Connectors>
        <ssd:ParameterBindings><ssd:ParameterBinding source="resources/b.ssv"/></ssd:ParameterBindings>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="u"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0.0" stopTime="1.0">
    <ssd:Annotations>
      <ssc:Annotation type="org.cosim-engine.stepping">
        <engine:Stepping xmlns:engine="urn:cosim-engine:ssp:stepping" stepSize="{H}" algorithm="propagating"/>
      </ssc:Annotation>
    </ssd:Annotations>
  </ssd:DefaultExperiment>
</ssd:SystemStructureDescription>
"#
    );
    std::fs::write(d.join("SystemStructure.ssd"), ssd).unwrap();
    let ssv = |name: &str, items: &str| {
        format!(
            r#"<?xml version="1.0" encoding="UTF-8"?>
<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="{name}">
  <ssv:Parameters>{items}</ssv:Parameters>
</ssv:ParameterSet>
"#
        )
    };
    let a = ssv(
        "a",
        &format!(
            r#"<ssv:Parameter name="u"><ssv:Real value="{U_A}"/></ssv:Parameter><ssv:Parameter name="k"><ssv:Real value="{K_A}"/></ssv:Parameter><ssv:Parameter name="order"><ssv:Integer value="2"/></ssv:Parameter><ssv:Parameter name="label"><ssv:String value="lead"/></ssv:Parameter>"#
        ),
    );
    let b = ssv(
        "b",
        &format!(
            r#"<ssv:Parameter name="k"><ssv:Real value="{K_B}"/></ssv:Parameter><ssv:Parameter name="gain"><ssv:Real value="{GAIN_B}"/></ssv:Parameter>"#
        ),
    );
    std::fs::write(d.join("resources/a.ssv"), a).unwrap();
    std::fs::write(d.join("resources/b.ssv"), b).unwrap();
    d
}

/// The chain over the FMI 2.0 archive, opened.
pub fn chain(name: &str) -> Arc<System> {
    let d = chain_dir(name, &tiny(), &tiny());
    Arc::new(System::open(&d).unwrap_or_else(|e| panic!("{}: {e}", d.display())))
}

/// The same chain built in code from the FMI 2.0 archive.
pub fn chain_in_code() -> SystemBuilder {
    let mut b = SystemBuilder::new("chain");
    b.add_fmu("a", &tiny()).unwrap();
    b.add_fmu("b", &tiny()).unwrap();
    b.connect("a.y", "b.u").unwrap();
    for (p, v) in [
        ("a.u", Value::Real(U_A)),
        ("a.k", Value::Real(K_A)),
        ("a.order", Value::Integer(2)),
        ("a.label", Value::String("lead".into())),
        ("b.k", Value::Real(K_B)),
        ("b.gain", Value::Real(GAIN_B)),
    ] {
        b.set_parameter(p, v).unwrap();
    }
    b.step_size(H).stop_time(1.0);
    b
}

/// The lead integrator's state at every point 0..=steps: x(n) from x(0) = 0 with u = U_A.
pub fn lead(steps: usize) -> Vec<f64> {
    let mut x = vec![0.0];
    for n in 0..steps {
        x.push(tiny_step(x[n], U_A, K_A, H));
    }
    x
}

/// `|a - b| <= 1e-13 max(1, |b|)` at every index, or a panic naming the first index that is not.
pub fn assert_close(got: &[f64], want: &[f64], what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: lengths");
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= 1e-13 * w.abs().max(1.0),
            "{what}[{i}]: {g} against {w}"
        );
    }
}

/// Runs `system` by hand for `steps` steps of H with `algorithm`, recording `recorded`.
pub fn by_hand(
    system: &Arc<System>,
    algorithm: AlgorithmKind,
    steps: u64,
    recorded: &[&str],
) -> Table {
    let mut exec = Execution::new(Arc::clone(system), H).unwrap();
    exec.set_algorithm(algorithm.build()).unwrap();
    let names = names(recorded);
    let rec = exec.add_observer(Recorder::new(system, &Output::Memory, Some(&names)).unwrap());
    exec.initialize().unwrap();
    for _ in 0..steps {
        exec.step().unwrap();
    }
    exec.terminate().unwrap();
    exec.remove_observer::<Recorder>(rec)
        .and_then(Recorder::into_table)
        .unwrap()
}

/// `seconds` of `system` at H, every output of every component recorded.
pub fn run_all(system: &Arc<System>, seconds: f64) -> Table {
    let mut exec = Execution::new(Arc::clone(system), H).unwrap();
    let rec = exec.add_observer(Recorder::new(system, &Output::Memory, None).unwrap());
    exec.simulate_until(seconds, 1_000_000).unwrap();
    exec.terminate().unwrap();
    exec.remove_observer::<Recorder>(rec)
        .and_then(Recorder::into_table)
        .unwrap()
}

pub fn names(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| s.to_string()).collect()
}

pub fn bits(t: &Table, name: &str) -> Vec<u64> {
    t.column(name)
        .unwrap_or_else(|| panic!("{name} not recorded"))
        .iter()
        .map(|x| x.to_bits())
        .collect()
}

pub fn assert_bitwise_equal(a: &Table, b: &Table, what: &str) {
    assert_eq!(a.header, b.header, "{what}");
    assert!(a.columns[0].len() > 10, "{what}: a run of some length");
    for (name, (x, y)) in a.header.iter().zip(a.columns.iter().zip(&b.columns)) {
        let xb: Vec<u64> = x.iter().map(|v| v.to_bits()).collect();
        let yb: Vec<u64> = y.iter().map(|v| v.to_bits()).collect();
        assert!(xb == yb, "{what}: {name} differs");
    }
}

/// A test double in Rust: `y = k u` with direct feedthrough (its description says so), `u`
/// and `y` in `unit`.
pub struct Gain {
    description: ModelDescription,
    k: f64,
}

impl Gain {
    pub fn new(k: f64) -> Arc<Self> {
        Self::with_unit(k, None)
    }

    pub fn with_unit(k: f64, unit: Option<&str>) -> Arc<Self> {
        let (mut u, mut y) = (
            Variable::new("u", 0, VarType::Real, Causality::Input),
            Variable::new("y", 1, VarType::Real, Causality::Output),
        );
        if let Some(unit) = unit {
            u = u.with_unit(unit);
            y = y.with_unit(unit);
        }
        let description = ModelDescription::new("Gain")
            .with(u)
            .unwrap()
            .with(y)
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

//! How an execution moves its FMUs from one communication point to the next, behind a trait.
//!
//! Three algorithms, named for what they do (the SSP stepping annotation's `algorithm`, the
//! command line's `--algorithm`):
//!
//! - `propagating` (the default): at each communication point the links are taken along the
//!   feedthrough order (an input is set only after every input its source output depends on),
//!   so an output that depends on an input this point sets is read after it is set; then every
//!   FMU steps from the same point. With no direct feedthrough it is Jacobi.
//! - `jacobi`: every output is read first, then every input set; then every FMU steps from the
//!   same point. What libcosim's fixed-step algorithm does.
//! - `gauss-seidel`: the sequential Gauss-Seidel of the co-simulation literature: the FMUs
//!   step one after the other, in the SSD's order of components, each after its inputs are set
//!   from the outputs as they are now: those of FMUs earlier in the order already at the end
//!   of the step, the others still at its start. At each communication point the links are
//!   also taken along the feedthrough order, so observers see consistent inputs.
//!
//! In initialisation mode every algorithm sets the initial inputs along the feedthrough order.

use crate::description::VarType;
use crate::instances::Instances;
use crate::system::{Link, System};
use crate::value::Values;
use crate::{Error, Result};

/// A co-simulation algorithm: what the execution calls at each stage of a run.
pub trait Algorithm: Send {
    /// The name recorded with the results (the RunReport, the Parquet metadata).
    fn name(&self) -> &str;

    /// Once per run, before initialisation: whatever the algorithm derives from the system.
    fn setup(&mut self, system: &System) -> Result<()>;

    /// In initialisation mode, at the start time: give every input its initial value.
    fn initialize(&mut self, fmus: &mut Instances<'_>, t: f64) -> Result<()>;

    /// At communication point `t`, before the observers see it: outputs to inputs.
    fn exchange(&mut self, fmus: &mut Instances<'_>, t: f64) -> Result<()>;

    /// Every FMU from `t` to `t + h`.
    fn do_step(&mut self, fmus: &mut Instances<'_>, t: f64, h: f64) -> Result<()>;
}

/// The built-in algorithms, by name.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum AlgorithmKind {
    /// Fixed step, links along the feedthrough order before every FMU steps.
    #[default]
    Propagating,
    /// Fixed step, all outputs read, then all inputs set.
    Jacobi,
    /// Sequential: each FMU steps after its inputs are set from the freshest outputs.
    GaussSeidel,
}

impl AlgorithmKind {
    /// Every name `parse` accepts.
    pub const NAMES: &'static str = "propagating, jacobi or gauss-seidel";

    /// `propagating`, `jacobi` or `gauss-seidel`.
    pub fn parse(name: &str) -> Result<Self> {
        match name {
            "propagating" => Ok(AlgorithmKind::Propagating),
            "jacobi" => Ok(AlgorithmKind::Jacobi),
            "gauss-seidel" => Ok(AlgorithmKind::GaussSeidel),
            other => Err(Error::System(format!(
                "unknown algorithm {other:?} ({})",
                Self::NAMES
            ))),
        }
    }

    /// The name `parse` reads.
    pub fn name(self) -> &'static str {
        match self {
            AlgorithmKind::Propagating => "propagating",
            AlgorithmKind::Jacobi => "jacobi",
            AlgorithmKind::GaussSeidel => "gauss-seidel",
        }
    }

    /// A new instance of the algorithm.
    pub fn build(self) -> Box<dyn Algorithm> {
        match self {
            AlgorithmKind::Propagating => Box::new(FixedStep::propagating()),
            AlgorithmKind::Jacobi => Box::new(FixedStep::jacobi()),
            AlgorithmKind::GaussSeidel => Box::new(GaussSeidel::default()),
        }
    }
}

impl std::fmt::Display for AlgorithmKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Every FMU steps from the same communication point: `propagating` or `jacobi`.
pub struct FixedStep {
    propagate: bool,
    links: Propagation,
}

impl FixedStep {
    /// Links along the feedthrough order, then every FMU steps.
    pub fn propagating() -> Self {
        FixedStep {
            propagate: true,
            links: Propagation::default(),
        }
    }

    /// All outputs read, then all inputs set, then every FMU steps.
    pub fn jacobi() -> Self {
        FixedStep {
            propagate: false,
            links: Propagation::default(),
        }
    }
}

impl Algorithm for FixedStep {
    fn name(&self) -> &str {
        if self.propagate {
            "propagating"
        } else {
            "jacobi"
        }
    }

    fn setup(&mut self, system: &System) -> Result<()> {
        self.links = Propagation::new(&system.links);
        Ok(())
    }

    fn initialize(&mut self, fmus: &mut Instances<'_>, _t: f64) -> Result<()> {
        self.links.propagate(fmus)
    }

    fn exchange(&mut self, fmus: &mut Instances<'_>, _t: f64) -> Result<()> {
        if self.propagate {
            self.links.propagate(fmus)
        } else {
            self.links.jacobi(fmus)
        }
    }

    fn do_step(&mut self, fmus: &mut Instances<'_>, t: f64, h: f64) -> Result<()> {
        for c in 0..fmus.len() {
            fmus.do_step(c, t, h)?;
        }
        Ok(())
    }
}

/// Sequential Gauss-Seidel: the FMUs step one after the other in the SSD's order, each on the
/// outputs as they are when its turn comes.
#[derive(Default)]
pub struct GaussSeidel {
    links: Propagation,
    /// Per component, the batches that feed it, in feedthrough order.
    inputs_of: Vec<Vec<usize>>,
}

impl Algorithm for GaussSeidel {
    fn name(&self) -> &str {
        "gauss-seidel"
    }

    fn setup(&mut self, system: &System) -> Result<()> {
        self.links = Propagation::new(&system.links);
        self.inputs_of = vec![Vec::new(); system.components.len()];
        for (k, b) in self.links.batches.iter().enumerate() {
            self.inputs_of[b.to].push(k);
        }
        Ok(())
    }

    fn initialize(&mut self, fmus: &mut Instances<'_>, _t: f64) -> Result<()> {
        self.links.propagate(fmus)
    }

    fn exchange(&mut self, fmus: &mut Instances<'_>, _t: f64) -> Result<()> {
        self.links.propagate(fmus)
    }

    fn do_step(&mut self, fmus: &mut Instances<'_>, t: f64, h: f64) -> Result<()> {
        for c in 0..fmus.len() {
            for &k in &self.inputs_of[c] {
                self.links.transfer(fmus, k)?;
            }
            fmus.do_step(c, t, h)?;
        }
        Ok(())
    }
}

/// Consecutive links (in propagation order) from one component to another of one type: one
/// get and one set call for all of them. Resolved once per run.
struct Batch {
    from: usize,
    to: usize,
    ty: VarType,
    from_vrs: Vec<u32>,
    to_vrs: Vec<u32>,
    label: String,
}

fn batches(links: &[Link]) -> Vec<Batch> {
    let mut out: Vec<Batch> = Vec::new();
    for l in links {
        match out.last_mut() {
            Some(b) if b.from == l.from.0 && b.to == l.to.0 && b.ty == l.ty => {
                b.from_vrs.push(l.from.1);
                b.to_vrs.push(l.to.1);
                b.label.push_str(", ");
                b.label.push_str(&l.label);
            }
            _ => out.push(Batch {
                from: l.from.0,
                to: l.to.0,
                ty: l.ty,
                from_vrs: vec![l.from.1],
                to_vrs: vec![l.to.1],
                label: l.label.clone(),
            }),
        }
    }
    out
}

/// The values of one batch in transit (of its type's field).
#[derive(Default)]
struct Transit {
    reals: Vec<f64>,
    ints: Vec<i32>,
    bools: Vec<bool>,
    strings: Vec<String>,
    /// The types FMI 3.0 adds.
    values: Option<Values>,
}

fn get_batch(fmus: &mut Instances<'_>, b: &Batch, v: &mut Transit) -> Result<()> {
    match b.ty {
        VarType::Real => {
            v.reals.resize(b.from_vrs.len(), 0.0);
            fmus.get_real(b.from, &b.from_vrs, &mut v.reals)
        }
        VarType::Integer => {
            v.ints.resize(b.from_vrs.len(), 0);
            fmus.get_integer(b.from, &b.from_vrs, &mut v.ints)
        }
        VarType::Boolean => {
            v.bools.resize(b.from_vrs.len(), false);
            fmus.get_boolean(b.from, &b.from_vrs, &mut v.bools)
        }
        VarType::String => {
            v.strings = fmus.get_string(b.from, &b.from_vrs)?;
            Ok(())
        }
        other => {
            let values = v
                .values
                .get_or_insert_with(|| Values::zeros(other, 0).expect("a type FMI 3.0 adds"));
            fmus.get_values(b.from, &b.from_vrs, values)
        }
    }
}

fn set_batch(fmus: &mut Instances<'_>, b: &Batch, v: &Transit) -> Result<()> {
    match b.ty {
        VarType::Real => fmus.set_real(b.to, &b.to_vrs, &v.reals),
        VarType::Integer => fmus.set_integer(b.to, &b.to_vrs, &v.ints),
        VarType::Boolean => fmus.set_boolean(b.to, &b.to_vrs, &v.bools),
        VarType::String => {
            let texts: Vec<&str> = v.strings.iter().map(String::as_str).collect();
            fmus.set_strings(b.to, &b.to_vrs, &texts)
        }
        _ => match &v.values {
            Some(values) => fmus.set_values(b.to, &b.to_vrs, values),
            None => Ok(()),
        },
    }
}

/// The links of a system resolved into batches, with the buffers they travel in: no
/// allocation per step.
#[derive(Default)]
struct Propagation {
    batches: Vec<Batch>,
    transit: Vec<Transit>,
}

impl Propagation {
    fn new(links: &[Link]) -> Self {
        let batches = batches(links);
        let transit = batches.iter().map(|_| Transit::default()).collect();
        Propagation { batches, transit }
    }

    /// Batch `k`: get from its source, set into its target.
    fn transfer(&mut self, fmus: &mut Instances<'_>, k: usize) -> Result<()> {
        let (b, v) = (&self.batches[k], &mut self.transit[k]);
        get_batch(fmus, b, v).map_err(|e| e.context(&b.label))?;
        set_batch(fmus, b, v).map_err(|e| e.context(&b.label))
    }

    /// Every batch in feedthrough order, each set right after it is read.
    fn propagate(&mut self, fmus: &mut Instances<'_>) -> Result<()> {
        for k in 0..self.batches.len() {
            self.transfer(fmus, k)?;
        }
        Ok(())
    }

    /// Every batch read, then every batch set.
    fn jacobi(&mut self, fmus: &mut Instances<'_>) -> Result<()> {
        for (b, v) in self.batches.iter().zip(&mut self.transit) {
            get_batch(fmus, b, v).map_err(|e| e.context(&b.label))?;
        }
        for (b, v) in self.batches.iter().zip(&self.transit) {
            set_batch(fmus, b, v).map_err(|e| e.context(&b.label))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn link(from: (usize, u32), to: (usize, u32), ty: VarType, label: &str) -> Link {
        Link {
            from,
            to,
            ty,
            label: label.into(),
        }
    }

    /// Links merge into one batch exactly when they are consecutive and share the source
    /// component, the target component and the type; order and labels are kept.
    #[test]
    fn consecutive_links_of_one_pair_and_type_share_a_batch() {
        let links = [
            link((0, 1), (1, 10), VarType::Real, "a"),
            link((0, 2), (1, 11), VarType::Real, "b"),
            link((0, 3), (1, 12), VarType::Integer, "c"),
            link((1, 5), (0, 1), VarType::Real, "d"),
            link((0, 6), (2, 7), VarType::Real, "e"),
            link((0, 4), (1, 13), VarType::Real, "f"),
            link((2, 8), (1, 14), VarType::Real, "g"),
        ];
        let got: Vec<_> = batches(&links)
            .into_iter()
            .map(|b| (b.from, b.to, b.ty, b.from_vrs, b.to_vrs, b.label))
            .collect();
        let want = vec![
            (
                0,
                1,
                VarType::Real,
                vec![1, 2],
                vec![10, 11],
                "a, b".to_string(),
            ),
            (0, 1, VarType::Integer, vec![3], vec![12], "c".into()),
            (1, 0, VarType::Real, vec![5], vec![1], "d".into()),
            (0, 2, VarType::Real, vec![6], vec![7], "e".into()),
            (0, 1, VarType::Real, vec![4], vec![13], "f".into()),
            (2, 1, VarType::Real, vec![8], vec![14], "g".into()),
        ];
        assert_eq!(got, want);
    }

    #[test]
    fn algorithms_are_parsed_by_the_names_they_print() {
        for k in [
            AlgorithmKind::Propagating,
            AlgorithmKind::Jacobi,
            AlgorithmKind::GaussSeidel,
        ] {
            assert_eq!(AlgorithmKind::parse(k.name()).unwrap(), k);
            assert_eq!(k.build().name(), k.name());
        }
        let e = AlgorithmKind::parse("sideways").unwrap_err().to_string();
        assert!(e.contains("unknown algorithm \"sideways\""), "{e}");
    }
}

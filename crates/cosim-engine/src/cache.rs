//! The Real values read from each FMU at the current communication point, so that an observer
//! (a recorder) reading a variable the exchange has just read gets it without another
//! fmi2GetReal.
//!
//! A value stays valid until something can change it: an fmi2DoStep of its FMU, a Common call
//! (initialisation, terminate, reset), or a set on its FMU. A set of Real inputs keeps the
//! cached outputs that do not depend on those inputs by the FMU's ModelStructure (FMI 2.0.4
//! section 2.2.8: an output's `dependencies` list the inputs it depends on directly; a
//! Co-Simulation output with none listed does not change when an input is set); any other set
//! (a parameter, an Integer or Boolean, a String) forgets every value of that FMU.

use crate::Causality;
use crate::VarType;
use crate::system::Component;

/// The largest value reference cached: values are kept in a table indexed by value reference
/// (an FMU's are small numbers here); a larger one is always read from the FMU.
const MAX_CACHED_VR: u32 = 1 << 16;

/// One FMU's cached values and what its outputs depend on.
#[derive(Debug, Default)]
struct FmuCache {
    /// By value reference: (generation, value); valid when its generation is `current`.
    values: Vec<(u64, f64)>,
    /// The generation of the values read since the last change.
    current: u64,
    /// Real output value reference -> the Real input value references it depends on
    /// directly (None: on every input, the attribute being absent).
    depends: Vec<(u32, Option<Vec<u32>>)>,
    /// The Real inputs' value references.
    inputs: Vec<u32>,
}

impl FmuCache {
    fn of(component: &Component) -> FmuCache {
        let md = component.description();
        let real = |name: &str| {
            md.variable(name)
                .filter(|v| v.ty == VarType::Real)
                .map(|v| v.vr)
        };
        let inputs = md
            .variables
            .iter()
            .filter(|v| v.ty == VarType::Real && v.causality == Causality::Input)
            .map(|v| v.vr)
            .collect();
        let depends = md
            .outputs()
            .filter(|v| v.ty == VarType::Real)
            .map(|v| {
                let list = md
                    .output_dependencies
                    .get(&v.name)
                    .cloned()
                    .unwrap_or(None)
                    .map(|names| names.iter().filter_map(|n| real(n)).collect());
                (v.vr, list)
            })
            .collect();
        FmuCache {
            values: Vec::new(),
            current: 1,
            depends,
            inputs,
        }
    }

    fn cached(&self, vr: u32) -> Option<f64> {
        match self.values.get(vr as usize) {
            Some(&(g, x)) if g == self.current => Some(x),
            _ => None,
        }
    }

    fn store(&mut self, vr: u32, x: f64) {
        if vr >= MAX_CACHED_VR {
            return;
        }
        let i = vr as usize;
        if self.values.len() <= i {
            self.values.resize(i + 1, (0, 0.0));
        }
        self.values[i] = (self.current, x);
    }

    fn forget(&mut self) {
        self.current += 1;
    }
}

/// The cached values of every FMU of an execution, indexed as `System::components`.
#[derive(Debug, Default)]
pub(crate) struct ValueCache {
    fmus: Vec<FmuCache>,
    /// Values served without an FMU call so far.
    served: u64,
    /// Scratch: the value references not cached in a request, and their values.
    missing: Vec<u32>,
    fetched: Vec<f64>,
}

impl ValueCache {
    pub(crate) fn new(components: &[Component]) -> ValueCache {
        ValueCache {
            fmus: components.iter().map(FmuCache::of).collect(),
            served: 0,
            missing: Vec::new(),
            fetched: Vec::new(),
        }
    }

    /// Fills `out` for `vrs` of FMU `c`: the cached values directly, the others by `read`
    /// (called once, with the missing value references only, and not at all when every value
    /// is cached), which are cached in turn.
    pub(crate) fn get(
        &mut self,
        c: usize,
        vrs: &[u32],
        out: &mut [f64],
        read: impl FnOnce(&[u32], &mut [f64]) -> crate::Result<()>,
    ) -> crate::Result<()> {
        let Some(fmu) = self.fmus.get_mut(c) else {
            return read(vrs, out);
        };
        self.missing.clear();
        for (&vr, slot) in vrs.iter().zip(out.iter_mut()) {
            match fmu.cached(vr) {
                Some(x) => *slot = x,
                None => self.missing.push(vr),
            }
        }
        self.served += (vrs.len() - self.missing.len()) as u64;
        if self.missing.is_empty() {
            return Ok(());
        }
        if self.missing.len() == vrs.len() {
            read(vrs, out)?;
            for (&vr, &x) in vrs.iter().zip(out.iter()) {
                fmu.store(vr, x);
            }
            return Ok(());
        }
        self.fetched.clear();
        self.fetched.resize(self.missing.len(), 0.0);
        read(&self.missing, &mut self.fetched)?;
        let mut fetched = self.missing.iter().zip(self.fetched.iter());
        for (&vr, slot) in vrs.iter().zip(out.iter_mut()) {
            // the missing ones come in the order of `vrs`
            if fmu.cached(vr).is_none()
                && let Some((_, &x)) = fetched.next()
            {
                *slot = x;
            }
        }
        for (&vr, &x) in self.missing.iter().zip(self.fetched.iter()) {
            fmu.store(vr, x);
        }
        Ok(())
    }

    /// FMU `c`'s Real variables `vrs` were set: only its outputs that depend on none of them
    /// stay, and only if every one of them is an input.
    pub(crate) fn after_set_real(&mut self, c: usize, vrs: &[u32]) {
        let Some(fmu) = self.fmus.get_mut(c) else {
            return;
        };
        let old = fmu.current;
        fmu.forget();
        if !vrs.iter().all(|vr| fmu.inputs.contains(vr)) {
            return;
        }
        let now = fmu.current;
        for (output, list) in &fmu.depends {
            let Some(list) = list else { continue };
            if vrs.iter().any(|s| list.contains(s)) {
                continue;
            }
            if let Some(slot) = fmu.values.get_mut(*output as usize)
                && slot.0 == old
            {
                slot.0 = now;
            }
        }
    }

    /// Values served without an FMU call so far.
    pub(crate) fn served(&self) -> u64 {
        self.served
    }

    /// Every value of FMU `c` is forgotten (it stepped, or something else was set).
    pub(crate) fn forget(&mut self, c: usize) {
        if let Some(fmu) = self.fmus.get_mut(c) {
            fmu.forget();
        }
    }

    /// Every value of every FMU is forgotten.
    pub(crate) fn forget_all(&mut self) {
        self.fmus.iter_mut().for_each(FmuCache::forget);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An FMU with inputs 0 and 1 and outputs 10 (on nothing), 11 (on input 0) and 12 (on
    /// every input).
    fn cache() -> ValueCache {
        let fmu = FmuCache {
            values: Vec::new(),
            current: 1,
            depends: vec![(10, Some(vec![])), (11, Some(vec![0])), (12, None)],
            inputs: vec![0, 1],
        };
        ValueCache {
            fmus: vec![fmu],
            ..ValueCache::default()
        }
    }

    /// Reads through the cache, counting the value references the FMU was asked for; the
    /// FMU's value of vr is vr + `base`.
    fn read(c: &mut ValueCache, vrs: &[u32], base: f64, asked: &mut Vec<u32>) -> Vec<f64> {
        let mut out = vec![f64::NAN; vrs.len()];
        c.get(0, vrs, &mut out, |v, o| {
            asked.extend_from_slice(v);
            for (x, vr) in o.iter_mut().zip(v) {
                *x = f64::from(*vr) + base;
            }
            Ok(())
        })
        .unwrap();
        out
    }

    #[test]
    fn a_value_read_once_is_served_again_and_only_the_missing_ones_are_asked_for() {
        let mut c = cache();
        let mut asked = Vec::new();
        assert_eq!(read(&mut c, &[10, 11], 0.0, &mut asked), [10.0, 11.0]);
        assert_eq!(asked, [10, 11]);
        asked.clear();
        // 10 and 11 cached (the FMU would now say otherwise: base 100), 12 asked for
        assert_eq!(
            read(&mut c, &[12, 10, 11], 100.0, &mut asked),
            [112.0, 10.0, 11.0]
        );
        assert_eq!(asked, [12]);
        asked.clear();
        assert_eq!(read(&mut c, &[11, 12], 200.0, &mut asked), [11.0, 112.0]);
        assert!(asked.is_empty());
        // a value reference asked twice in one request, between cached ones
        assert_eq!(
            read(&mut c, &[10, 13, 11, 13], 300.0, &mut asked),
            [10.0, 313.0, 11.0, 313.0]
        );
        assert_eq!(asked, [13, 13]);
        asked.clear();
        // beyond the table: read every time
        let big = MAX_CACHED_VR + 1;
        read(&mut c, &[big], 0.0, &mut asked);
        read(&mut c, &[big], 0.0, &mut asked);
        assert_eq!(asked, [big, big]);
    }

    #[test]
    fn setting_an_input_forgets_exactly_the_outputs_that_depend_on_it() {
        let mut c = cache();
        let mut asked = Vec::new();
        read(&mut c, &[10, 11, 12], 0.0, &mut asked);
        c.after_set_real(0, &[1]);
        asked.clear();
        // input 1: 11 (on input 0 only) and 10 stay, 12 (on every input) goes
        assert_eq!(
            read(&mut c, &[10, 11, 12], 100.0, &mut asked),
            [10.0, 11.0, 112.0]
        );
        assert_eq!(asked, [12]);
        c.after_set_real(0, &[0]);
        asked.clear();
        assert_eq!(
            read(&mut c, &[10, 11, 12], 200.0, &mut asked),
            [10.0, 211.0, 212.0]
        );
        assert_eq!(asked, [11, 12]);
    }

    #[test]
    fn a_set_of_anything_but_inputs_a_step_or_a_reset_forgets_everything() {
        let mut c = cache();
        let mut asked = Vec::new();
        let all = [10, 11, 12];
        read(&mut c, &all, 0.0, &mut asked);
        // value reference 5 is no input (a tunable parameter, say)
        c.after_set_real(0, &[0, 5]);
        asked.clear();
        read(&mut c, &all, 1.0, &mut asked);
        assert_eq!(asked, all);
        c.forget(0);
        asked.clear();
        read(&mut c, &all, 2.0, &mut asked);
        assert_eq!(asked, all);
        c.forget_all();
        asked.clear();
        assert_eq!(read(&mut c, &all, 3.0, &mut asked), [13.0, 14.0, 15.0]);
        assert_eq!(asked, all);
    }
}

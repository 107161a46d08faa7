//! What a run of a system file takes when its caller gives only some of it, as the command
//! line and the Python package decide it alike: the file opened by its kind ([`open_any`]),
//! then the start, stop and step ([`plan`]). The step is the caller's, else for a lone FMU
//! fmpy's rule over the run (so that `simulate X.fmu` and fmpy's `simulate_fmu` take the same
//! points), else the system's stepping annotation, else the smallest DefaultExperiment
//! stepSize of its components, else 2 ms.

use crate::error::{Context as _, err};
use crate::{Result, System};
use std::path::Path;

/// A system file as its extension says: an `.fmu` is a system of that FMU alone, its
/// component named after the file (dots made underscores); anything else is SSP (an .ssp, an
/// .ssd or a folder holding SystemStructure.ssd), whose components and parameter files must
/// lie inside it unless `allow_outside_references`. The flag says whether it is a lone FMU.
pub fn open_any(path: &Path, allow_outside_references: bool) -> Result<(System, bool)> {
    let is_fmu = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("fmu"));
    if is_fmu {
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().replace('.', "_"))
            .filter(|s| !s.is_empty())
            .unwrap_or_else(|| "fmu".to_string());
        Ok((System::from_fmu(path, &name)?, true))
    } else {
        let spec = crate::ssp::open_with(path, allow_outside_references)?;
        Ok((System::resolve(spec)?, false))
    }
}

/// The times of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plan {
    /// The system's start time.
    pub start: f64,
    /// The caller's stop time, else the system's.
    pub stop: f64,
    /// The communication step (module documentation).
    pub step: f64,
}

/// The run of `system` (a `lone_fmu` from [`open_any`]) with the caller's `stop` and `step`
/// where given (module documentation). No stop time anywhere is an error naming the system.
pub fn plan(system: &System, lone_fmu: bool, stop: Option<f64>, step: Option<f64>) -> Result<Plan> {
    let start = system.experiment.start_time;
    let stop = stop.or(system.experiment.stop_time).with_kind(crate::Error::System, || {
        format!(
            "{}: no stop time (neither the DefaultExperiment's stopTime nor one given: --stop, simulate(stop=...))",
            system.origin()
        )
    })?;
    let step = step
        .or(if lone_fmu {
            fmpy_step(stop - start, system.experiment.step_size)
        } else {
            None
        })
        .or(system.experiment.step_size)
        .or_else(|| {
            system
                .components
                .iter()
                .filter_map(|c| c.description().default_step)
                .reduce(f64::min)
        })
        .unwrap_or(0.002);
    if !(step.is_finite() && step > 0.0) {
        return Err(err!(
            Limit,
            "the communication step must be finite and > 0, got {step}"
        ));
    }
    Ok(Plan { start, stop, step })
}

/// fmpy's communication step for a lone FMU over a run of `span` seconds (fmpy 0.3
/// `simulate_fmu`): the declared step doubled while it gives more than 1000 steps, else
/// `auto_interval`, a power of ten near span / 1000 scaled into 500 to 1000 steps. None for a
/// span that is not finite and > 0.
pub fn fmpy_step(span: f64, declared: Option<f64>) -> Option<f64> {
    if !(span > 0.0 && span.is_finite()) {
        return None;
    }
    if let Some(mut h) = declared.filter(|h| *h > 0.0 && h.is_finite()) {
        while span / h > 1000.0 {
            h *= 2.0;
        }
        return Some(h);
    }
    let mut h = 10f64.powf(span.log10().round() - 3.0);
    let n = span / h;
    if n >= 2500.0 {
        h *= 5.0;
    } else if n >= 2000.0 {
        h *= 4.0;
    } else if n >= 1000.0 {
        h *= 2.0;
    } else if n <= 200.0 {
        h /= 5.0;
    } else if n <= 250.0 {
        h /= 4.0;
    } else if n <= 500.0 {
        h /= 2.0;
    }
    Some(h)
}

#[cfg(test)]
mod tests {
    use super::fmpy_step;

    /// The values fmpy 0.3.32 computes (`fmpy.simulation.auto_interval`, and `simulate_fmu`'s
    /// doubling of a declared step) for the Reference-FMUs' experiments.
    #[test]
    fn the_default_step_of_a_lone_fmu_is_fmpys() {
        let near = |got: Option<f64>, want: f64| {
            let got = got.unwrap();
            assert!((got - want).abs() <= 1e-12 * want, "{got} against {want}");
        };
        near(fmpy_step(20.0, Some(0.01)), 0.02); // VanDerPol: 2000 steps, doubled
        near(fmpy_step(10.0, Some(0.2)), 0.2); // Stair
        near(fmpy_step(3.0, Some(0.01)), 0.01); // BouncingBall
        // no stepSize: fmpy.simulation.auto_interval
        near(fmpy_step(2.0, None), 0.004);
        near(fmpy_step(1.0, None), 0.002);
        near(fmpy_step(10.0, None), 0.02);
        near(fmpy_step(3.0, None), 0.005);
        near(fmpy_step(1e8 - 1e-5, None), 1e5); // Roberts
        assert_eq!(fmpy_step(0.0, None), None);
        assert_eq!(fmpy_step(f64::NAN, Some(0.1)), None);
    }
}

//! FMI 3.0 Co-Simulation: a library (one dlopen of a binary) and its instances, each with its
//! own [`Sink`] (crate documentation). Instances are made without event mode, without early
//! return and without intermediate updates.

use crate::sink::{Environment, Sink, Status, deliver, text_of};
use crate::{CallError, CallResult, StepEnd, c_text, c_texts, lengths};
use fmi_sys::fmi3 as b;
use std::ffi::{c_char, c_void};
use std::path::Path;
use std::sync::Arc;

/// The logger of every instance of this module: the FMU's message to the sink behind
/// `environment`.
///
/// # Safety
/// Called by an FMU with the environment pointer an instance of this module was made with;
/// `category` and `message` null or NUL-terminated.
unsafe extern "C" fn log_message(
    environment: b::fmi3InstanceEnvironment,
    status: b::fmi3Status,
    category: b::fmi3String,
    message: b::fmi3String,
) {
    // SAFETY: the FMU's arguments, null or NUL-terminated (FMI 3.0.2 section 2.3.1)
    let (category, text) = unsafe { (text_of(category), text_of(message)) };
    // SAFETY: the environment pointer of an instance of this module (it passes no other)
    unsafe {
        deliver(
            environment as *const Environment,
            Status::from_fmi3(status),
            category,
            text,
        )
    };
}

/// An FMI 3.0 binary, loaded.
pub struct Fmi3Library {
    binding: b::Fmi3Binding,
}

impl std::fmt::Debug for Fmi3Library {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Fmi3Library").finish_non_exhaustive()
    }
}

macro_rules! entry_points {
    ($($f:ident),* $(,)?) => {
        /// Every FMI 3.0 function (FMI 3.0.2 section 2.3): what an FMU must export, whichever
        /// interfaces it implements.
        pub const ENTRY_POINTS: &[&str] = &[$(stringify!($f)),*];

        impl Fmi3Library {
            /// The functions of [`ENTRY_POINTS`] the library does not export (empty when it
            /// exports them all).
            pub fn missing_entry_points(&self) -> Vec<&'static str> {
                let mut missing = Vec::new();
                $( if self.binding.$f.is_err() { missing.push(stringify!($f)); } )*
                missing
            }
        }
    };
}

entry_points!(
    fmi3GetVersion,
    fmi3SetDebugLogging,
    fmi3InstantiateModelExchange,
    fmi3InstantiateCoSimulation,
    fmi3InstantiateScheduledExecution,
    fmi3FreeInstance,
    fmi3EnterInitializationMode,
    fmi3ExitInitializationMode,
    fmi3EnterEventMode,
    fmi3Terminate,
    fmi3Reset,
    fmi3GetFloat32,
    fmi3GetFloat64,
    fmi3GetInt8,
    fmi3GetUInt8,
    fmi3GetInt16,
    fmi3GetUInt16,
    fmi3GetInt32,
    fmi3GetUInt32,
    fmi3GetInt64,
    fmi3GetUInt64,
    fmi3GetBoolean,
    fmi3GetString,
    fmi3GetBinary,
    fmi3GetClock,
    fmi3SetFloat32,
    fmi3SetFloat64,
    fmi3SetInt8,
    fmi3SetUInt8,
    fmi3SetInt16,
    fmi3SetUInt16,
    fmi3SetInt32,
    fmi3SetUInt32,
    fmi3SetInt64,
    fmi3SetUInt64,
    fmi3SetBoolean,
    fmi3SetString,
    fmi3SetBinary,
    fmi3SetClock,
    fmi3GetNumberOfVariableDependencies,
    fmi3GetVariableDependencies,
    fmi3GetFMUState,
    fmi3SetFMUState,
    fmi3FreeFMUState,
    fmi3SerializedFMUStateSize,
    fmi3SerializeFMUState,
    fmi3DeserializeFMUState,
    fmi3GetDirectionalDerivative,
    fmi3GetAdjointDerivative,
    fmi3EnterConfigurationMode,
    fmi3ExitConfigurationMode,
    fmi3GetIntervalDecimal,
    fmi3GetIntervalFraction,
    fmi3GetShiftDecimal,
    fmi3GetShiftFraction,
    fmi3SetIntervalDecimal,
    fmi3SetIntervalFraction,
    fmi3SetShiftDecimal,
    fmi3SetShiftFraction,
    fmi3EvaluateDiscreteStates,
    fmi3UpdateDiscreteStates,
    fmi3EnterContinuousTimeMode,
    fmi3CompletedIntegratorStep,
    fmi3SetTime,
    fmi3SetContinuousStates,
    fmi3GetContinuousStateDerivatives,
    fmi3GetEventIndicators,
    fmi3GetContinuousStates,
    fmi3GetNominalsOfContinuousStates,
    fmi3GetNumberOfEventIndicators,
    fmi3GetNumberOfContinuousStates,
    fmi3EnterStepMode,
    fmi3GetOutputDerivatives,
    fmi3DoStep,
    fmi3ActivateModelPartition,
);

impl Fmi3Library {
    /// dlopen of the binary at `path` (`missing_entry_points` says what it lacks).
    pub fn open(path: &Path) -> Result<Self, String> {
        // SAFETY: loading runs the library's initialisers; that is what importing an FMU is,
        // and the caller names an FMU binary. Its functions are only called through the
        // bindings, with the FMI 3.0 signatures they were generated from.
        let binding = unsafe { b::Fmi3Binding::new(path) }
            .map_err(|e| format!("cannot load {}: {e}", path.display()))?;
        Ok(Fmi3Library { binding })
    }

    /// fmi3InstantiateCoSimulation(name, token, resource_path, visible, logging_on, no event
    /// mode, no early return, no intermediate variables) with `sink` behind the environment
    /// pointer. Requires every entry point.
    pub fn instantiate_co_simulation(
        self: &Arc<Self>,
        name: &str,
        instantiation_token: &str,
        resource_path: &str,
        visible: bool,
        logging_on: bool,
        sink: Arc<dyn Sink>,
    ) -> Result<Fmi3Instance, String> {
        let missing = self.missing_entry_points();
        if !missing.is_empty() {
            return Err(format!("the binary lacks {}", missing.join(", ")));
        }
        let c_name = c_text("instance name", name)?;
        let c_token = c_text("instantiation token", instantiation_token)?;
        let c_resources = c_text("resource path", resource_path)?;
        let environment = Box::new(Environment { sink });
        // SAFETY: every entry point is present; the strings are NUL-terminated and live across
        // the call; no intermediate variables (null, 0); `environment` is boxed (a fixed
        // address) and kept by the instance until after fmi3FreeInstance
        let instance = unsafe {
            self.binding.fmi3InstantiateCoSimulation(
                c_name.as_ptr(),
                c_token.as_ptr(),
                c_resources.as_ptr(),
                visible,
                logging_on,
                false,
                false,
                std::ptr::null(),
                0,
                (&*environment as *const Environment) as *mut c_void,
                Some(log_message),
                None,
            )
        };
        if instance.is_null() {
            return Err("fmi3InstantiateCoSimulation returned NULL".into());
        }
        Ok(Fmi3Instance {
            library: Arc::clone(self),
            instance,
            _environment: environment,
            bools: Vec::new(),
        })
    }
}

/// One FMI 3.0 Co-Simulation instance; fmi3FreeInstance on drop.
pub struct Fmi3Instance {
    library: Arc<Fmi3Library>,
    instance: b::fmi3Instance,
    // dropped after fmi3FreeInstance
    _environment: Box<Environment>,
    /// Reused for Booleans (the caller's ints, FMI 3.0's bools).
    bools: Vec<bool>,
}

// SAFETY: as for Fmi2Instance: FMI 3.0 allows calls on an instance from any thread as long as
// they do not overlap (section 2.2.? "thread safety": not required per instance), which
// `&mut self` on every call and the absence of Sync guarantee; the sink is Send + Sync.
unsafe impl Send for Fmi3Instance {}

fn status(s: b::fmi3Status) -> CallResult {
    let s = Status::from_fmi3(s);
    if s.succeeded() {
        Ok(())
    } else {
        Err(CallError::Status(s))
    }
}

/// What fmi3DoStep's flags say about the step: a request to terminate (and nothing else) is
/// the FMU ending the simulation at its last successful time; without event mode and early
/// return, an event or an early return means the step did not complete.
fn completed(event: bool, terminate: bool, early: bool, last: f64) -> CallResult<StepEnd> {
    if event || early {
        return Err(CallError::Arguments(format!(
            "returned OK with eventHandlingNeeded = {event}, terminateSimulation = {terminate}, \
             earlyReturn = {early} (lastSuccessfulTime {last}); the instance uses neither event \
             mode nor early return, so the step did not complete"
        )));
    }
    if terminate {
        return Ok(StepEnd::Terminated { at: last });
    }
    Ok(StepEnd::Completed)
}

impl Fmi3Instance {
    fn b(&self) -> &b::Fmi3Binding {
        &self.library.binding
    }

    /// fmi3SetDebugLogging(logging_on, categories) (none: every category).
    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[&str]) -> CallResult {
        let c = c_texts(categories)?;
        let ptrs: Vec<*const c_char> = c.iter().map(|s| s.as_ptr()).collect();
        // SAFETY: a live instance; `ptrs` holds `ptrs.len()` NUL-terminated strings alive
        // across the call
        status(unsafe {
            self.b()
                .fmi3SetDebugLogging(self.instance, logging_on, ptrs.len(), ptrs.as_ptr())
        })
    }

    /// fmi3EnterInitializationMode(no tolerance, start, no stop time).
    pub fn enter_initialization_mode(&mut self, start: f64) -> CallResult {
        // SAFETY: a live instance, plain values
        status(unsafe {
            self.b()
                .fmi3EnterInitializationMode(self.instance, false, 0.0, start, false, 0.0)
        })
    }

    /// fmi3ExitInitializationMode (to Step Mode, as without event mode).
    pub fn exit_initialization_mode(&mut self) -> CallResult {
        // SAFETY: a live instance
        status(unsafe { self.b().fmi3ExitInitializationMode(self.instance) })
    }

    /// fmi3Terminate.
    pub fn terminate(&mut self) -> CallResult {
        // SAFETY: a live instance
        status(unsafe { self.b().fmi3Terminate(self.instance) })
    }

    /// fmi3Reset.
    pub fn reset(&mut self) -> CallResult {
        // SAFETY: a live instance
        status(unsafe { self.b().fmi3Reset(self.instance) })
    }

    /// fmi3DoStep(t, h, noSetFMUStatePriorToCurrentPoint): completed, or the FMU ended the
    /// simulation (terminateSimulation); a step that raises the event or early-return flag did
    /// not complete (`completed`).
    pub fn do_step(&mut self, t: f64, h: f64, no_set_prior: bool) -> CallResult<StepEnd> {
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, t);
        // SAFETY: a live instance; the four out-pointers point at locals
        status(unsafe {
            self.b().fmi3DoStep(
                self.instance,
                t,
                h,
                no_set_prior,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        })?;
        completed(event, terminate, early, last)
    }

    /// fmi3GetBoolean of `vrs` into `out` as 1 (true) or 0 (false).
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [i32]) -> CallResult {
        at_least("fmi3GetBoolean", vrs.len(), out.len())?;
        let mut bools = std::mem::take(&mut self.bools);
        bools.clear();
        bools.resize(out.len(), false);
        // SAFETY: a live instance; `vrs` holds `vrs.len()` references, `bools` room for the
        // `bools.len()` values passed as nValues (a C bool is a Rust bool, and the FMU writes
        // only 0 or 1 into it: FMI 3.0.2 section 2.2.6.1)
        let r = status(unsafe {
            self.b().fmi3GetBoolean(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                bools.as_mut_ptr(),
                bools.len(),
            )
        });
        if r.is_ok() {
            for (o, &x) in out.iter_mut().zip(&bools) {
                *o = i32::from(x);
            }
        }
        self.bools = bools;
        r
    }

    /// fmi3GetString of `vrs`, copied out at once.
    pub fn get_string(&mut self, vrs: &[u32]) -> CallResult<Vec<String>> {
        let mut ptrs: Vec<b::fmi3String> = vec![std::ptr::null(); vrs.len()];
        // SAFETY: a live instance; room for `vrs.len()` pointers
        status(unsafe {
            self.b().fmi3GetString(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                ptrs.as_mut_ptr(),
                ptrs.len(),
            )
        })?;
        // SAFETY: each pointer is null or NUL-terminated and valid until the FMU's next call
        Ok(ptrs.iter().map(|&p| unsafe { text_of(p) }).collect())
    }

    /// fmi3SetBoolean (0 false, anything else true).
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> CallResult {
        at_least("fmi3SetBoolean", vrs.len(), values.len())?;
        let mut bools = std::mem::take(&mut self.bools);
        bools.clear();
        bools.extend(values.iter().map(|&x| x != 0));
        // SAFETY: a live instance; `vrs` holds `vrs.len()` references, `bools` the `bools.len()`
        // values passed as nValues
        let r = status(unsafe {
            self.b().fmi3SetBoolean(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                bools.as_ptr(),
                bools.len(),
            )
        });
        self.bools = bools;
        r
    }

    /// fmi3SetString (a text holding a NUL byte is refused before the call).
    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> CallResult {
        lengths("fmi3SetString", vrs.len(), values.len())?;
        let c = c_texts(values)?;
        let ptrs: Vec<b::fmi3String> = c.iter().map(|s| s.as_ptr()).collect();
        // SAFETY: a live instance; `ptrs` holds `vrs.len()` NUL-terminated strings alive across
        // the call
        status(unsafe {
            self.b().fmi3SetString(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                ptrs.as_ptr(),
                ptrs.len(),
            )
        })
    }
}

/// fmi3Get<Type> / fmi3Set<Type> of the numeric types: `nValues` is the length of the value
/// slice, each scalar taking one value and each array its elements (FMI 3.0.2 section 2.2.6.3),
/// so the slice must hold at least one value per reference.
macro_rules! numeric_accessors {
    ($($get:ident $set:ident $cget:ident $cset:ident $t:ty;)*) => {
        impl Fmi3Instance {
            $(
                #[doc = concat!(stringify!($cget), " of `vrs` into `out`.")]
                pub fn $get(&mut self, vrs: &[u32], out: &mut [$t]) -> CallResult {
                    at_least(stringify!($cget), vrs.len(), out.len())?;
                    // SAFETY: a live instance; `vrs` holds `vrs.len()` references and `out`
                    // room for the `out.len()` values passed as nValues
                    status(unsafe {
                        self.b().$cget(
                            self.instance,
                            vrs.as_ptr(),
                            vrs.len(),
                            out.as_mut_ptr(),
                            out.len(),
                        )
                    })
                }

                #[doc = concat!(stringify!($cset), " of `vrs` to `values`.")]
                pub fn $set(&mut self, vrs: &[u32], values: &[$t]) -> CallResult {
                    at_least(stringify!($cset), vrs.len(), values.len())?;
                    // SAFETY: as the getter; the FMU only reads the `values.len()` values
                    status(unsafe {
                        self.b().$cset(
                            self.instance,
                            vrs.as_ptr(),
                            vrs.len(),
                            values.as_ptr(),
                            values.len(),
                        )
                    })
                }
            )*
        }
    };
}

numeric_accessors! {
    get_float32 set_float32 fmi3GetFloat32 fmi3SetFloat32 f32;
    get_float64 set_float64 fmi3GetFloat64 fmi3SetFloat64 f64;
    get_int8 set_int8 fmi3GetInt8 fmi3SetInt8 i8;
    get_uint8 set_uint8 fmi3GetUInt8 fmi3SetUInt8 u8;
    get_int16 set_int16 fmi3GetInt16 fmi3SetInt16 i16;
    get_uint16 set_uint16 fmi3GetUInt16 fmi3SetUInt16 u16;
    get_int32 set_int32 fmi3GetInt32 fmi3SetInt32 i32;
    get_uint32 set_uint32 fmi3GetUInt32 fmi3SetUInt32 u32;
    get_int64 set_int64 fmi3GetInt64 fmi3SetInt64 i64;
    get_uint64 set_uint64 fmi3GetUInt64 fmi3SetUInt64 u64;
}

fn at_least(what: &str, vrs: usize, values: usize) -> CallResult {
    if values >= vrs {
        Ok(())
    } else {
        Err(CallError::Arguments(format!(
            "{what}: {vrs} value references but room for {values} values"
        )))
    }
}

impl Fmi3Instance {
    /// fmi3GetBinary of `vrs` (scalars), each value copied out at once. A value longer than
    /// `max_len` bytes is an error naming its value reference, not a copy.
    pub fn get_binary(&mut self, vrs: &[u32], max_len: usize) -> CallResult<Vec<Vec<u8>>> {
        let mut sizes = vec![0usize; vrs.len()];
        let mut ptrs: Vec<b::fmi3Binary> = vec![std::ptr::null(); vrs.len()];
        // SAFETY: a live instance; room for `vrs.len()` sizes and pointers
        status(unsafe {
            self.b().fmi3GetBinary(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                sizes.as_mut_ptr(),
                ptrs.as_mut_ptr(),
                ptrs.len(),
            )
        })?;
        let mut out = Vec::with_capacity(vrs.len());
        for ((&p, &n), vr) in ptrs.iter().zip(&sizes).zip(vrs) {
            if n > max_len {
                return Err(CallError::Arguments(format!(
                    "fmi3GetBinary: value reference {vr} returned {n} bytes, more than the {max_len} allowed"
                )));
            }
            if n == 0 {
                out.push(Vec::new());
            } else if p.is_null() {
                return Err(CallError::Arguments(format!(
                    "fmi3GetBinary: value reference {vr} returned {n} bytes at a null pointer"
                )));
            } else {
                // SAFETY: the FMU returned `n` bytes at `p`, valid until its next call (FMI
                // 3.0.2 section 2.2.6.3); copied at once
                out.push(unsafe { std::slice::from_raw_parts(p, n) }.to_vec());
            }
        }
        Ok(out)
    }

    /// fmi3SetBinary of `vrs` (scalars) to `values`.
    pub fn set_binary(&mut self, vrs: &[u32], values: &[&[u8]]) -> CallResult {
        lengths("fmi3SetBinary", vrs.len(), values.len())?;
        let sizes: Vec<usize> = values.iter().map(|v| v.len()).collect();
        let ptrs: Vec<b::fmi3Binary> = values.iter().map(|v| v.as_ptr()).collect();
        // SAFETY: a live instance; `sizes` and `ptrs` hold `vrs.len()` entries, each pointer
        // to that many bytes, alive across the call
        status(unsafe {
            self.b().fmi3SetBinary(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                sizes.as_ptr(),
                ptrs.as_ptr(),
                ptrs.len(),
            )
        })
    }
}

impl Drop for Fmi3Instance {
    fn drop(&mut self) {
        // SAFETY: the instance is live and freed exactly once, here; the environment it may
        // still log through is dropped only after this returns
        unsafe { self.b().fmi3FreeInstance(self.instance) };
    }
}

/// The resourcePath of an FMU unpacked into `dir` (FMI 3.0.2 section 2.3.1): the absolute path
/// of its `resources` folder with a trailing separator.
pub fn resource_path(dir: &Path) -> Result<String, String> {
    let abs = std::path::absolute(dir.join("resources"))
        .map_err(|e| format!("{}: no absolute path: {e}", dir.display()))?;
    let mut s = abs
        .to_str()
        .ok_or_else(|| format!("{} is not UTF-8", abs.display()))?
        .to_string();
    s.push(std::path::MAIN_SEPARATOR);
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_step_with_an_event_or_early_return_did_not_complete_and_terminate_ends_the_run() {
        assert_eq!(
            completed(false, false, false, 0.002),
            Ok(StepEnd::Completed)
        );
        assert_eq!(
            completed(false, true, false, 0.001),
            Ok(StepEnd::Terminated { at: 0.001 })
        );
        for (flags, name) in [
            ((true, false, false), "eventHandlingNeeded = true"),
            ((true, true, false), "terminateSimulation = true"),
            ((false, false, true), "earlyReturn = true"),
        ] {
            let e = completed(flags.0, flags.1, flags.2, 0.001)
                .unwrap_err()
                .to_string();
            assert!(
                e.contains(name) && e.contains("lastSuccessfulTime 0.001"),
                "{e}"
            );
        }
    }

    #[test]
    fn the_resource_path_ends_with_a_separator() {
        let p = resource_path(Path::new("/tmp/a b")).unwrap();
        assert_eq!(p, "/tmp/a b/resources/");
    }

    #[test]
    fn the_entry_point_list_is_the_standards() {
        assert_eq!(ENTRY_POINTS.len(), 75);
        assert!(ENTRY_POINTS.contains(&"fmi3DoStep"));
    }
}

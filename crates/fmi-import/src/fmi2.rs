//! FMI 2.0 Co-Simulation: a library (one dlopen of a binary) and its instances, each with its
//! own [`Sink`] (crate documentation).

use crate::sink::{Environment, Sink, Status, cut, deliver, text_of};
use crate::{CallError, CallResult, StepEnd, c_text, c_texts, lengths};
use fmi_sys::fmi2 as b;
use std::ffi::{c_char, c_int, c_void};
use std::path::Path;
use std::sync::Arc;

unsafe extern "C" {
    /// The variadic logger of src/fmi2_logger.c: formats, then calls `fmi_import_fmi2_message`.
    fn fmi_import_fmi2_logger(
        environment: b::fmi2ComponentEnvironment,
        instance_name: b::fmi2String,
        status: b::fmi2Status,
        category: b::fmi2String,
        message: b::fmi2String,
        ...
    );
}

/// Called by the C shim with the formatted text of one message.
///
/// # Safety
/// Called only by `fmi_import_fmi2_logger`, with the environment pointer an instance of this
/// module was made with, `category` null or NUL-terminated, `text` valid for `len` bytes.
#[unsafe(no_mangle)]
unsafe extern "C" fn fmi_import_fmi2_message(
    environment: *mut c_void,
    status: c_int,
    category: *const c_char,
    text: *const c_char,
    len: usize,
    truncated: c_int,
) {
    let body = if text.is_null() || len == 0 {
        String::new()
    } else {
        // SAFETY: the shim passes a buffer of at least `len` bytes, alive for this call
        let bytes = unsafe { std::slice::from_raw_parts(text.cast::<u8>(), len) };
        cut(bytes, truncated != 0)
    };
    // SAFETY: category is null or NUL-terminated (the FMU's argument, passed through)
    let category = unsafe { text_of(category) };
    // SAFETY: the environment pointer of an instance of this module (it passes no other)
    unsafe {
        deliver(
            environment as *const Environment,
            Status::from_fmi2(status),
            category,
            body,
        )
    };
}

/// An FMI 2.0 binary, loaded.
pub struct Fmi2Library {
    binding: b::Fmi2Binding,
}

impl std::fmt::Debug for Fmi2Library {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Fmi2Library").finish_non_exhaustive()
    }
}

macro_rules! entry_points {
    ($($f:ident),* $(,)?) => {
        /// Every FMI 2.0 common and Co-Simulation function (FMI 2.0.4 sections 2.1 and 4.2):
        /// what a Co-Simulation FMU must export.
        pub const ENTRY_POINTS: &[&str] = &[$(stringify!($f)),*];

        impl Fmi2Library {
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
    fmi2GetTypesPlatform,
    fmi2GetVersion,
    fmi2SetDebugLogging,
    fmi2Instantiate,
    fmi2FreeInstance,
    fmi2SetupExperiment,
    fmi2EnterInitializationMode,
    fmi2ExitInitializationMode,
    fmi2Terminate,
    fmi2Reset,
    fmi2GetReal,
    fmi2GetInteger,
    fmi2GetBoolean,
    fmi2GetString,
    fmi2SetReal,
    fmi2SetInteger,
    fmi2SetBoolean,
    fmi2SetString,
    fmi2GetFMUstate,
    fmi2SetFMUstate,
    fmi2FreeFMUstate,
    fmi2SerializedFMUstateSize,
    fmi2SerializeFMUstate,
    fmi2DeSerializeFMUstate,
    fmi2GetDirectionalDerivative,
    fmi2SetRealInputDerivatives,
    fmi2GetRealOutputDerivatives,
    fmi2DoStep,
    fmi2CancelStep,
    fmi2GetStatus,
    fmi2GetRealStatus,
    fmi2GetIntegerStatus,
    fmi2GetBooleanStatus,
    fmi2GetStringStatus,
);

impl Fmi2Library {
    /// dlopen of the binary at `path`; its entry points are looked up, none is required yet
    /// (`missing_entry_points`).
    pub fn open(path: &Path) -> Result<Self, String> {
        // SAFETY: loading runs the library's initialisers; that is what importing an FMU is,
        // and the caller names an FMU binary. Its functions are only called through the
        // bindings, with the FMI 2.0 signatures they were generated from.
        let binding = unsafe { b::Fmi2Binding::new(path) }
            .map_err(|e| format!("cannot load {}: {e}", path.display()))?;
        Ok(Fmi2Library { binding })
    }

    /// fmi2Instantiate(name, fmi2CoSimulation, guid, resource_uri, visible, logging_on) with
    /// this crate's logger and `sink` behind the environment pointer. Requires every entry
    /// point (`missing_entry_points` empty).
    pub fn instantiate(
        self: &Arc<Self>,
        name: &str,
        guid: &str,
        resource_uri: &str,
        visible: bool,
        logging_on: bool,
        sink: Arc<dyn Sink>,
    ) -> Result<Fmi2Instance, String> {
        let missing = self.missing_entry_points();
        if !missing.is_empty() {
            return Err(format!("the binary lacks {}", missing.join(", ")));
        }
        let c_name = c_text("instance name", name)?;
        let c_guid = c_text("guid", guid)?;
        let c_resources = c_text("resource location", resource_uri)?;
        let environment = Box::new(Environment { sink });
        let callbacks = Box::new(b::fmi2CallbackFunctions {
            logger: Some(fmi_import_fmi2_logger),
            allocateMemory: Some(libc::calloc),
            freeMemory: Some(libc::free),
            stepFinished: None,
            componentEnvironment: (&*environment as *const Environment) as *mut c_void,
        });
        // SAFETY: every entry point is present (checked above); the strings are NUL-terminated
        // and live across the call; `callbacks` and `environment` are boxed, so their addresses
        // stay fixed, and the instance keeps both until after fmi2FreeInstance (FMI 2.0.4
        // section 2.1.5: the functions pointer must stay valid for the instance's lifetime)
        let component = unsafe {
            self.binding.fmi2Instantiate(
                c_name.as_ptr(),
                b::fmi2Type_fmi2CoSimulation,
                c_guid.as_ptr(),
                c_resources.as_ptr(),
                &*callbacks,
                c_int::from(visible),
                c_int::from(logging_on),
            )
        };
        if component.is_null() {
            return Err("fmi2Instantiate returned NULL".into());
        }
        Ok(Fmi2Instance {
            library: Arc::clone(self),
            component,
            _callbacks: callbacks,
            _environment: environment,
        })
    }
}

/// One FMI 2.0 Co-Simulation instance; fmi2FreeInstance on drop.
pub struct Fmi2Instance {
    library: Arc<Fmi2Library>,
    component: b::fmi2Component,
    // dropped after fmi2FreeInstance (Drop runs before the fields are dropped)
    _callbacks: Box<b::fmi2CallbackFunctions>,
    _environment: Box<Environment>,
}

// SAFETY: the instance is a handle the FMU hands out; FMI 2.0 allows calling it from any thread
// as long as no two calls on it overlap (section 2.1.6: an FMU is not required to be
// thread-safe per instance), which `&mut self` on every call and the absence of Sync
// guarantee. The sink behind the environment is Send + Sync.
unsafe impl Send for Fmi2Instance {}

fn status(s: b::fmi2Status) -> CallResult {
    let s = Status::from_fmi2(s);
    if s.succeeded() {
        Ok(())
    } else {
        Err(CallError::Status(s))
    }
}

impl Fmi2Instance {
    fn b(&self) -> &b::Fmi2Binding {
        &self.library.binding
    }

    /// fmi2SetDebugLogging(logging_on, categories).
    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[&str]) -> CallResult {
        let c = c_texts(categories)?;
        let ptrs: Vec<*const c_char> = c.iter().map(|s| s.as_ptr()).collect();
        // SAFETY: a live component; `ptrs` holds `ptrs.len()` NUL-terminated strings alive
        // across the call
        status(unsafe {
            self.b().fmi2SetDebugLogging(
                self.component,
                c_int::from(logging_on),
                ptrs.len(),
                ptrs.as_ptr(),
            )
        })
    }

    /// fmi2SetupExperiment(no tolerance, start, no stop time).
    pub fn setup_experiment(&mut self, start: f64) -> CallResult {
        // SAFETY: a live component, plain values
        status(unsafe {
            self.b()
                .fmi2SetupExperiment(self.component, 0, 0.0, start, 0, 0.0)
        })
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> CallResult {
        // SAFETY: a live component
        status(unsafe { self.b().fmi2EnterInitializationMode(self.component) })
    }

    /// fmi2ExitInitializationMode.
    pub fn exit_initialization_mode(&mut self) -> CallResult {
        // SAFETY: a live component
        status(unsafe { self.b().fmi2ExitInitializationMode(self.component) })
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> CallResult {
        // SAFETY: a live component
        status(unsafe { self.b().fmi2Terminate(self.component) })
    }

    /// fmi2Reset.
    pub fn reset(&mut self) -> CallResult {
        // SAFETY: a live component
        status(unsafe { self.b().fmi2Reset(self.component) })
    }

    /// fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint): completed, or, on fmi2Discard with
    /// fmi2Terminated true, the FMU ended the simulation at its last successful time
    /// (`StepEnd::Terminated`). Any other Discard is an error, and so is Pending (an
    /// asynchronous step, which a Co-Simulation FMU may only return when asked for one).
    pub fn do_step(&mut self, t: f64, h: f64, no_set_prior: bool) -> CallResult<StepEnd> {
        // SAFETY: a live component, plain values
        let st = status(unsafe {
            self.b()
                .fmi2DoStep(self.component, t, h, c_int::from(no_set_prior))
        });
        match st {
            Ok(()) => Ok(StepEnd::Completed),
            Err(CallError::Status(Status::Discard)) => match self.terminated()? {
                Some(at) => Ok(StepEnd::Terminated { at }),
                None => Err(CallError::Status(Status::Discard)),
            },
            Err(e) => Err(e),
        }
    }

    /// After fmi2DoStep returned fmi2Discard: the FMU's last successful time if it ended the
    /// simulation (fmi2GetBooleanStatus(fmi2Terminated) true, then
    /// fmi2GetRealStatus(fmi2LastSuccessfulTime)), None if it did not. An FMU that cannot
    /// answer either question did not say it ended: None.
    fn terminated(&mut self) -> CallResult<Option<f64>> {
        let mut done: b::fmi2Boolean = 0;
        // SAFETY: a live component; one fmi2Boolean out-value
        let asked = status(unsafe {
            self.b().fmi2GetBooleanStatus(
                self.component,
                b::fmi2StatusKind_fmi2Terminated,
                &mut done,
            )
        });
        if asked.is_err() || done == 0 {
            return Ok(None);
        }
        let mut last: b::fmi2Real = f64::NAN;
        // SAFETY: as above; one fmi2Real out-value
        let asked = status(unsafe {
            self.b().fmi2GetRealStatus(
                self.component,
                b::fmi2StatusKind_fmi2LastSuccessfulTime,
                &mut last,
            )
        });
        Ok((asked.is_ok() && last.is_finite()).then_some(last))
    }

    /// fmi2GetReal of `vrs` into `out` (same length).
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> CallResult {
        lengths("fmi2GetReal", vrs.len(), out.len())?;
        // SAFETY: a live component; `vrs` and `out` hold `vrs.len()` elements each
        status(unsafe {
            self.b()
                .fmi2GetReal(self.component, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        })
    }

    /// fmi2GetInteger of `vrs` into `out`.
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> CallResult {
        lengths("fmi2GetInteger", vrs.len(), out.len())?;
        // SAFETY: as get_real (fmi2Integer is a C int, i32 here)
        status(unsafe {
            self.b()
                .fmi2GetInteger(self.component, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        })
    }

    /// fmi2GetBoolean of `vrs` into `out` (the FMU's ints: fmi2False is 0, fmi2True 1).
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [i32]) -> CallResult {
        lengths("fmi2GetBoolean", vrs.len(), out.len())?;
        // SAFETY: as get_real (fmi2Boolean is a C int)
        status(unsafe {
            self.b()
                .fmi2GetBoolean(self.component, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        })
    }

    /// fmi2GetString of `vrs`, copied out before the next call (FMI 2.0.4 section 2.1.7: the
    /// FMU's strings are valid until then).
    pub fn get_string(&mut self, vrs: &[u32]) -> CallResult<Vec<String>> {
        let mut ptrs: Vec<b::fmi2String> = vec![std::ptr::null(); vrs.len()];
        // SAFETY: a live component; `ptrs` has room for `vrs.len()` pointers
        status(unsafe {
            self.b()
                .fmi2GetString(self.component, vrs.as_ptr(), vrs.len(), ptrs.as_mut_ptr())
        })?;
        // SAFETY: each pointer is null or a NUL-terminated string the FMU keeps valid until
        // its next call, and it is read now
        Ok(ptrs.iter().map(|&p| unsafe { text_of(p) }).collect())
    }

    /// fmi2SetReal.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> CallResult {
        lengths("fmi2SetReal", vrs.len(), values.len())?;
        // SAFETY: a live component; both slices hold `vrs.len()` elements
        status(unsafe {
            self.b()
                .fmi2SetReal(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        })
    }

    /// fmi2SetInteger.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> CallResult {
        lengths("fmi2SetInteger", vrs.len(), values.len())?;
        // SAFETY: as set_real
        status(unsafe {
            self.b()
                .fmi2SetInteger(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        })
    }

    /// fmi2SetBoolean (0 false, anything else true, passed as the ints they are).
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> CallResult {
        lengths("fmi2SetBoolean", vrs.len(), values.len())?;
        // SAFETY: as set_real
        status(unsafe {
            self.b()
                .fmi2SetBoolean(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        })
    }

    /// fmi2SetString (a text holding a NUL byte is refused before the call).
    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> CallResult {
        lengths("fmi2SetString", vrs.len(), values.len())?;
        let c = c_texts(values)?;
        let ptrs: Vec<*const c_char> = c.iter().map(|s| s.as_ptr()).collect();
        // SAFETY: a live component; `ptrs` holds `vrs.len()` NUL-terminated strings that live
        // across the call (the FMU copies what it keeps, section 2.1.7)
        status(unsafe {
            self.b()
                .fmi2SetString(self.component, vrs.as_ptr(), vrs.len(), ptrs.as_ptr())
        })
    }
}

impl Drop for Fmi2Instance {
    fn drop(&mut self) {
        // SAFETY: the component is live and freed exactly once, here; the callbacks and the
        // environment it may still log through are dropped only after this returns
        unsafe { self.b().fmi2FreeInstance(self.component) };
    }
}

/// The fmuResourceLocation of an FMU unpacked into `dir` (FMI 2.0.4 section 2.1.5): the URI
/// of its `resources` folder, `file:///...`, percent-encoded.
pub fn resource_uri(dir: &Path) -> Result<String, String> {
    let abs = std::path::absolute(dir.join("resources"))
        .map_err(|e| format!("{}: no absolute path: {e}", dir.display()))?;
    url::Url::from_directory_path(&abs)
        .map(|u| u.to_string())
        .map_err(|()| format!("{} cannot be written as a file URI", abs.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_resource_location_is_a_percent_encoded_file_uri() {
        let u = resource_uri(Path::new("/tmp/a b#")).unwrap();
        assert_eq!(u, "file:///tmp/a%20b%23/resources/");
        assert_eq!(ENTRY_POINTS.len(), 34);
    }
}

//! Types.fmu: an FMI 3.0 Co-Simulation test FMU written straight against the FMI 3.0 C API
//! (FMI 3.0.2, chapters 2 and 4), not through the project's FMI layer, for importers' tests:
//! the layer serves FMI 3.0 from FMI 2.0 models and so has none of FMI 3.0's other types, and a
//! peer the importer's own exporter did not make checks it better. The model, with no FMI in
//! it, is [`model`]; `Types.xml` is its description.
//!
//! What it implements: instantiation (Co-Simulation only; the token and the resource path
//! checked, `resources/greeting.txt` read through the path with its trailing separator),
//! initialisation, fmi3DoStep, terminate, reset, and fmi3Get/fmi3Set of every type but Clock,
//! arrays as their elements in row-major order (nValues the sum of the variables' sizes).
//! Every other function answers fmi3Error, logging why. A panic never crosses the C boundary:
//! each entry point catches it and answers fmi3Fatal.

pub mod model;

use fmi_slave::fmi3::sys::*;
use model::{Ty, Types, vr};
use std::ffi::{CStr, CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

/// The longest resource file read (bytes); more is an error, not a read.
const MAX_RESOURCE_BYTES: u64 = 4096;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum State {
    Instantiated,
    Initialization,
    Step,
    Terminated,
}

struct Instance {
    name: String,
    environment: fmi3InstanceEnvironment,
    log: fmi3LogMessageCallback,
    state: State,
    model: Types,
    /// The Strings the last fmi3GetString returned, alive until the next.
    strings: Vec<CString>,
    /// The Binaries the last fmi3GetBinary returned, alive until the next.
    binaries: Vec<Vec<u8>>,
}

impl Instance {
    fn log(&self, status: fmi3Status, message: &str) {
        let Some(log) = self.log else { return };
        let text = CString::new(format!("{}: {}", self.name, message.replace('\0', " ")))
            .unwrap_or_default();
        let category = if status >= fmi3Status_fmi3Error {
            c"logStatusError"
        } else {
            c"logEvents"
        };
        // SAFETY: the importer's callback with its own environment pointer and two
        // NUL-terminated strings alive across the call (FMI 3.0.2 section 2.3.1)
        unsafe { log(self.environment, status, category.as_ptr(), text.as_ptr()) };
    }
}

/// Runs `f` on the instance behind `c` when the state is one of `states`; an error is logged
/// and answered fmi3Error, a panic fmi3Fatal.
///
/// # Safety
/// `c` is null or an instance this library made and has not freed (the importer's contract,
/// FMI 3.0.2 section 2.3.1).
unsafe fn with(
    c: fmi3Instance,
    function: &str,
    states: &[State],
    f: impl FnOnce(&mut Instance) -> Result<(), String>,
) -> fmi3Status {
    if c.is_null() {
        return fmi3Status_fmi3Error;
    }
    // SAFETY: non-null, so an instance of this library (the caller's contract), used by one
    // thread at a time (FMI 3.0.2 section 2.1.2)
    let inst = unsafe { &mut *(c as *mut Instance) };
    if !states.contains(&inst.state) {
        let message = format!("{function} is not allowed in state {:?}", inst.state);
        inst.log(fmi3Status_fmi3Error, &message);
        return fmi3Status_fmi3Error;
    }
    match catch_unwind(AssertUnwindSafe(|| f(inst))) {
        Ok(Ok(())) => fmi3Status_fmi3OK,
        Ok(Err(message)) => {
            inst.log(fmi3Status_fmi3Error, &format!("{function}: {message}"));
            fmi3Status_fmi3Error
        }
        Err(_) => fmi3Status_fmi3Fatal,
    }
}

const ANY: &[State] = &[
    State::Instantiated,
    State::Initialization,
    State::Step,
    State::Terminated,
];
const SETTABLE: &[State] = &[State::Instantiated, State::Initialization, State::Step];

/// The `n` elements at `p` (none when `n` is 0, whatever `p`).
///
/// # Safety
/// `p` points to `n` valid elements when `n > 0`.
unsafe fn slice<'a, T>(p: *const T, n: usize) -> Result<&'a [T], String> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(format!("a null pointer for {n} values"));
    }
    // SAFETY: non-null and `n` elements long (the caller's contract)
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// fmi3Get<Type> of a numeric type: every variable's values (an array's elements in order)
/// into `values`, which must hold exactly their number.
///
/// # Safety
/// As [`with`]; `vrs` holds `n` references and `values` room for `nv` values.
unsafe fn get_numbers<T: Copy>(
    c: fmi3Instance,
    function: &str,
    ty: Ty,
    (vrs, n, values, nv): (*const fmi3ValueReference, usize, *mut T, usize),
    get: impl Fn(&Types, u32, &mut Vec<T>),
) -> fmi3Status {
    let f = |inst: &mut Instance| {
        // SAFETY: `vrs` holds `n` references (the caller's contract)
        let vrs = unsafe { slice(vrs, n) }?;
        let mut all = Vec::new();
        for &r in vrs {
            Types::len(r, ty).ok_or(format!("no {ty:?} variable has value reference {r}"))?;
            get(&inst.model, r, &mut all);
        }
        if all.len() != nv {
            return Err(format!(
                "nValues is {nv}, but the variables asked for have {} values",
                all.len()
            ));
        }
        if nv > 0 {
            if values.is_null() {
                return Err("values is a null pointer".into());
            }
            // SAFETY: room for `nv` values (the caller's contract), non-null
            unsafe { std::ptr::copy_nonoverlapping(all.as_ptr(), values, nv) };
        }
        Ok(())
    };
    // SAFETY: the caller's contract, passed on
    unsafe { with(c, function, ANY, f) }
}

/// fmi3Set<Type> of a numeric type: `values` holds every variable's values in order.
///
/// # Safety
/// As [`with`]; `vrs` holds `n` references and `values` `nv` values.
unsafe fn set_numbers<T: Copy>(
    c: fmi3Instance,
    function: &str,
    ty: Ty,
    (vrs, n, values, nv): (*const fmi3ValueReference, usize, *const T, usize),
    set: impl Fn(&mut Types, u32, &[T]) -> Result<(), String>,
) -> fmi3Status {
    let f = |inst: &mut Instance| {
        // SAFETY: the caller's contract
        let (vrs, values) = unsafe { (slice(vrs, n)?, slice(values, nv)?) };
        let initialized = inst.state == State::Step;
        let mut at = 0;
        for &r in vrs {
            let len =
                Types::len(r, ty).ok_or(format!("no {ty:?} variable has value reference {r}"))?;
            Types::settable(r, initialized)?;
            let v = values.get(at..at + len).ok_or(format!(
                "nValues is {nv}, fewer than the variables set have"
            ))?;
            set(&mut inst.model, r, v)?;
            at += len;
        }
        if at != nv {
            return Err(format!("nValues is {nv}, but the variables set have {at}"));
        }
        Ok(())
    };
    // SAFETY: the caller's contract, passed on
    unsafe { with(c, function, SETTABLE, f) }
}

/// The scalar getter and setter of a numeric type with one input and one output (`input + k`,
/// wrapping), as the two entry points.
macro_rules! scalar_pair {
    ($get:ident [$gty:ident] $set:ident [$sty:ident] $c:ty, $ty:ident, $field:ident, $output:expr, $add:expr) => {
        #[doc = concat!(stringify!($get), ".")]
        ///
        /// # Safety
        /// FMI 3.0.2's contract for the function.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $get(
            c: fmi3Instance,
            vrs: *const fmi3ValueReference,
            n: usize,
            values: *mut $c,
            nv: usize,
        ) -> fmi3Status {
            // SAFETY: the importer's arguments, FMI 3.0.2's contract
            unsafe {
                get_numbers(
                    c,
                    stringify!($get),
                    Ty::$ty,
                    (vrs, n, values, nv),
                    |m, r, out| {
                        out.push(if r == $output {
                            $add(m.$field, m.k)
                        } else {
                            m.$field
                        })
                    },
                )
            }
        }
        const _: $gty = Some($get);

        #[doc = concat!(stringify!($set), ".")]
        ///
        /// # Safety
        /// FMI 3.0.2's contract for the function.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $set(
            c: fmi3Instance,
            vrs: *const fmi3ValueReference,
            n: usize,
            values: *const $c,
            nv: usize,
        ) -> fmi3Status {
            // SAFETY: the importer's arguments, FMI 3.0.2's contract
            unsafe {
                set_numbers(
                    c,
                    stringify!($set),
                    Ty::$ty,
                    (vrs, n, values, nv),
                    |m, _, v| {
                        m.$field = v[0];
                        Ok(())
                    },
                )
            }
        }
        const _: $sty = Some($set);
    };
}

scalar_pair!(fmi3GetFloat32 [fmi3GetFloat32TYPE] fmi3SetFloat32 [fmi3SetFloat32TYPE] f32, Float32, float32, vr::FLOAT32_OUTPUT, |x: f32, k: u64| x + k as f32);
scalar_pair!(fmi3GetInt8 [fmi3GetInt8TYPE] fmi3SetInt8 [fmi3SetInt8TYPE] i8, Int8, int8, vr::INT8_OUTPUT, |x: i8, k: u64| x.wrapping_add(k as i8));
scalar_pair!(fmi3GetUInt8 [fmi3GetUInt8TYPE] fmi3SetUInt8 [fmi3SetUInt8TYPE] u8, UInt8, uint8, vr::UINT8_OUTPUT, |x: u8, k: u64| x.wrapping_add(k as u8));
scalar_pair!(fmi3GetInt16 [fmi3GetInt16TYPE] fmi3SetInt16 [fmi3SetInt16TYPE] i16, Int16, int16, vr::INT16_OUTPUT, |x: i16, k: u64| x.wrapping_add(k as i16));
scalar_pair!(fmi3GetUInt16 [fmi3GetUInt16TYPE] fmi3SetUInt16 [fmi3SetUInt16TYPE] u16, UInt16, uint16, vr::UINT16_OUTPUT, |x: u16, k: u64| x.wrapping_add(k as u16));
scalar_pair!(fmi3GetUInt32 [fmi3GetUInt32TYPE] fmi3SetUInt32 [fmi3SetUInt32TYPE] u32, UInt32, uint32, vr::UINT32_OUTPUT, |x: u32, k: u64| x.wrapping_add(k as u32));

/// fmi3GetFloat64.
///
/// # Safety
/// FMI 3.0.2's contract for the function.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFloat64(
    c: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n: usize,
    values: *mut f64,
    nv: usize,
) -> fmi3Status {
    // SAFETY: the importer's arguments, FMI 3.0.2's contract
    unsafe {
        get_numbers(
            c,
            "fmi3GetFloat64",
            Ty::Float64,
            (vrs, n, values, nv),
            Types::get_f64,
        )
    }
}
const _: fmi3GetFloat64TYPE = Some(fmi3GetFloat64);

/// fmi3SetFloat64: the Float64 input and the array input.
///
/// # Safety
/// FMI 3.0.2's contract for the function.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFloat64(
    c: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n: usize,
    values: *const f64,
    nv: usize,
) -> fmi3Status {
    // SAFETY: the importer's arguments, FMI 3.0.2's contract
    unsafe {
        set_numbers(
            c,
            "fmi3SetFloat64",
            Ty::Float64,
            (vrs, n, values, nv),
            |m, r, v| {
                if r == vr::FLOAT64_ARRAY_INPUT {
                    m.array.copy_from_slice(v);
                } else {
                    m.float64 = v[0];
                }
                Ok(())
            },
        )
    }
}
const _: fmi3SetFloat64TYPE = Some(fmi3SetFloat64);

/// fmi3GetInt32.
///
/// # Safety
/// FMI 3.0.2's contract for the function.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetInt32(
    c: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n: usize,
    values: *mut i32,
    nv: usize,
) -> fmi3Status {
    // SAFETY: the importer's arguments, FMI 3.0.2's contract
    unsafe {
        get_numbers(
            c,
            "fmi3GetInt32",
            Ty::Int32,
            (vrs, n, values, nv),
            Types::get_i32,
        )
    }
}
const _: fmi3GetInt32TYPE = Some(fmi3GetInt32);

/// fmi3SetInt32.
///
/// # Safety
/// FMI 3.0.2's contract for the function.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetInt32(
    c: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n: usize,
    values: *const i32,
    nv: usize,
) -> fmi3Status {
    // SAFETY: the importer's arguments, FMI 3.0.2's contract
    unsafe {
        set_numbers(
            c,
            "fmi3SetInt32",
            Ty::Int32,
            (vrs, n, values, nv),
            |m, _, v| {
                m.int32 = v[0];
                Ok(())
            },
        )
    }
}
const _: fmi3SetInt32TYPE = Some(fmi3SetInt32);

/// fmi3GetInt64: the Int64 pair and the Enumeration pair.
///
/// # Safety
/// FMI 3.0.2's contract for the function.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetInt64(
    c: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n: usize,
    values: *mut i64,
    nv: usize,
) -> fmi3Status {
    // SAFETY: the importer's arguments, FMI 3.0.2's contract
    unsafe {
        get_numbers(
            c,
            "fmi3GetInt64",
            Ty::Int64,
            (vrs, n, values, nv),
            Types::get_i64,
        )
    }
}
const _: fmi3GetInt64TYPE = Some(fmi3GetInt64);

/// fmi3SetInt64: the Int64 input, and the Enumeration input (one of its items).
///
/// # Safety
/// FMI 3.0.2's contract for the function.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetInt64(
    c: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n: usize,
    values: *const i64,
    nv: usize,
) -> fmi3Status {
    // SAFETY: the importer's arguments, FMI 3.0.2's contract
    unsafe {
        set_numbers(
            c,
            "fmi3SetInt64",
            Ty::Int64,
            (vrs, n, values, nv),
            |m, r, v| {
                if r == vr::ENUMERATION_INPUT {
                    m.set_enumeration(v[0])
                } else {
                    m.int64 = v[0];
                    Ok(())
                }
            },
        )
    }
}
const _: fmi3SetInt64TYPE = Some(fmi3SetInt64);

/// fmi3GetUInt64: the UInt64 pair and the structural parameter `n`.
///
/// # Safety
/// FMI 3.0.2's contract for the function.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetUInt64(
    c: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n: usize,
    values: *mut u64,
    nv: usize,
) -> fmi3Status {
    // SAFETY: the importer's arguments, FMI 3.0.2's contract
    unsafe {
        get_numbers(
            c,
            "fmi3GetUInt64",
            Ty::UInt64,
            (vrs, n, values, nv),
            Types::get_u64,
        )
    }
}
const _: fmi3GetUInt64TYPE = Some(fmi3GetUInt64);

/// fmi3SetUInt64.
///
/// # Safety
/// FMI 3.0.2's contract for the function.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetUInt64(
    c: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n: usize,
    values: *const u64,
    nv: usize,
) -> fmi3Status {
    // SAFETY: the importer's arguments, FMI 3.0.2's contract
    unsafe {
        set_numbers(
            c,
            "fmi3SetUInt64",
            Ty::UInt64,
            (vrs, n, values, nv),
            |m, _, v| {
                m.uint64 = v[0];
                Ok(())
            },
        )
    }
}
const _: fmi3SetUInt64TYPE = Some(fmi3SetUInt64);

/// fmi3GetBoolean.
///
/// # Safety
/// FMI 3.0.2's contract for the function.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetBoolean(
    c: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n: usize,
    values: *mut bool,
    nv: usize,
) -> fmi3Status {
    // SAFETY: the importer's arguments, FMI 3.0.2's contract
    unsafe {
        get_numbers(
            c,
            "fmi3GetBoolean",
            Ty::Boolean,
            (vrs, n, values, nv),
            |m, r, out| out.push(m.get_bool(r)),
        )
    }
}
const _: fmi3GetBooleanTYPE = Some(fmi3GetBoolean);

/// fmi3SetBoolean: each value read as a byte (any non-zero byte is true), so that a C bool
/// holding something other than 0 or 1 is no undefined behaviour here.
///
/// # Safety
/// FMI 3.0.2's contract for the function.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetBoolean(
    c: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n: usize,
    values: *const bool,
    nv: usize,
) -> fmi3Status {
    // SAFETY: the importer's arguments, FMI 3.0.2's contract; a bool and a u8 have one size
    // and alignment, and every byte is a valid u8
    unsafe {
        set_numbers(
            c,
            "fmi3SetBoolean",
            Ty::Boolean,
            (vrs, n, values as *const u8, nv),
            |m, _, v| {
                m.boolean = v[0] != 0;
                Ok(())
            },
        )
    }
}
const _: fmi3SetBooleanTYPE = Some(fmi3SetBoolean);

/// fmi3GetString: pointers into the instance, valid until its next fmi3GetString.
///
/// # Safety
/// FMI 3.0.2's contract for the function.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetString(
    c: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n: usize,
    values: *mut fmi3String,
    nv: usize,
) -> fmi3Status {
    let f = |inst: &mut Instance| {
        // SAFETY: `vrs` holds `n` references
        let vrs = unsafe { slice(vrs, n) }?;
        if nv != vrs.len() || (nv > 0 && values.is_null()) {
            return Err(format!(
                "{nv} values for {} Strings, or a null pointer",
                vrs.len()
            ));
        }
        let mut texts = Vec::with_capacity(vrs.len());
        for &r in vrs {
            Types::len(r, Ty::String)
                .ok_or(format!("no String variable has value reference {r}"))?;
            texts.push(CString::new(inst.model.get_string(r)).map_err(|e| e.to_string())?);
        }
        inst.strings = texts;
        for (k, t) in inst.strings.iter().enumerate() {
            // SAFETY: room for `nv` pointers, checked non-null
            unsafe { *values.add(k) = t.as_ptr() };
        }
        Ok(())
    };
    // SAFETY: the importer's arguments, FMI 3.0.2's contract
    unsafe { with(c, "fmi3GetString", ANY, f) }
}
const _: fmi3GetStringTYPE = Some(fmi3GetString);

/// fmi3SetString: the String input and the String parameter; text must be UTF-8.
///
/// # Safety
/// FMI 3.0.2's contract for the function.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetString(
    c: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n: usize,
    values: *const fmi3String,
    nv: usize,
) -> fmi3Status {
    let f = |inst: &mut Instance| {
        // SAFETY: the importer's arrays of `n` references and `nv` values
        let (vrs, values) = unsafe { (slice(vrs, n)?, slice(values, nv)?) };
        if vrs.len() != values.len() {
            return Err(format!("{nv} values for {} Strings", vrs.len()));
        }
        let initialized = inst.state == State::Step;
        for (&r, &p) in vrs.iter().zip(values) {
            Types::len(r, Ty::String)
                .ok_or(format!("no String variable has value reference {r}"))?;
            Types::settable(r, initialized)?;
            if p.is_null() {
                return Err(format!("a null String for value reference {r}"));
            }
            // SAFETY: a NUL-terminated string alive across the call (FMI 3.0.2 section 2.2.6.3)
            let text = unsafe { CStr::from_ptr(p) }
                .to_str()
                .map_err(|_| format!("the String for value reference {r} is not UTF-8"))?
                .to_string();
            if r == vr::STRING_PARAMETER {
                inst.model.string_parameter = text;
            } else {
                inst.model.string = text;
            }
        }
        Ok(())
    };
    // SAFETY: the importer's arguments, FMI 3.0.2's contract
    unsafe { with(c, "fmi3SetString", SETTABLE, f) }
}
const _: fmi3SetStringTYPE = Some(fmi3SetString);

/// fmi3GetBinary: pointers into the instance, valid until its next fmi3GetBinary.
///
/// # Safety
/// FMI 3.0.2's contract for the function.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetBinary(
    c: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n: usize,
    sizes: *mut usize,
    values: *mut fmi3Binary,
    nv: usize,
) -> fmi3Status {
    let f = |inst: &mut Instance| {
        // SAFETY: `vrs` holds `n` references
        let vrs = unsafe { slice(vrs, n) }?;
        if nv != vrs.len() || (nv > 0 && (values.is_null() || sizes.is_null())) {
            return Err(format!(
                "{nv} values for {} Binaries, or a null pointer",
                vrs.len()
            ));
        }
        let mut all = Vec::with_capacity(vrs.len());
        for &r in vrs {
            Types::len(r, Ty::Binary)
                .ok_or(format!("no Binary variable has value reference {r}"))?;
            all.push(inst.model.get_binary(r));
        }
        inst.binaries = all;
        for (k, b) in inst.binaries.iter().enumerate() {
            // SAFETY: room for `nv` sizes and pointers, checked non-null
            unsafe {
                *sizes.add(k) = b.len();
                *values.add(k) = b.as_ptr();
            }
        }
        Ok(())
    };
    // SAFETY: the importer's arguments, FMI 3.0.2's contract
    unsafe { with(c, "fmi3GetBinary", ANY, f) }
}
const _: fmi3GetBinaryTYPE = Some(fmi3GetBinary);

/// fmi3SetBinary: the Binary input.
///
/// # Safety
/// FMI 3.0.2's contract for the function.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetBinary(
    c: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n: usize,
    sizes: *const usize,
    values: *const fmi3Binary,
    nv: usize,
) -> fmi3Status {
    let f = |inst: &mut Instance| {
        // SAFETY: the importer's arrays of `n` references and `nv` sizes and pointers
        let (vrs, sizes, values) =
            unsafe { (slice(vrs, n)?, slice(sizes, nv)?, slice(values, nv)?) };
        if vrs.len() != values.len() {
            return Err(format!("{nv} values for {} Binaries", vrs.len()));
        }
        for ((&r, &size), &p) in vrs.iter().zip(sizes).zip(values) {
            Types::len(r, Ty::Binary)
                .ok_or(format!("no Binary variable has value reference {r}"))?;
            Types::settable(r, inst.state == State::Step)?;
            // SAFETY: `size` bytes at `p` (FMI 3.0.2 section 2.2.6.3)
            inst.model.binary = unsafe { slice(p, size) }?.to_vec();
        }
        Ok(())
    };
    // SAFETY: the importer's arguments, FMI 3.0.2's contract
    unsafe { with(c, "fmi3SetBinary", SETTABLE, f) }
}
const _: fmi3SetBinaryTYPE = Some(fmi3SetBinary);

/// "3.0".
#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}
const _: fmi3GetVersionTYPE = Some(fmi3GetVersion);

/// fmi3SetDebugLogging: accepted; the instance logs its errors whatever the categories.
///
/// # Safety
/// FMI 3.0.2's contract for the function.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    c: fmi3Instance,
    _on: fmi3Boolean,
    _n: usize,
    _categories: *const fmi3String,
) -> fmi3Status {
    // SAFETY: the importer's instance
    unsafe { with(c, "fmi3SetDebugLogging", ANY, |_| Ok(())) }
}
const _: fmi3SetDebugLoggingTYPE = Some(fmi3SetDebugLogging);

/// The first line of `resources/greeting.txt` under `resource_path`, which must end with a
/// separator (FMI 3.0.2 section 2.3.1: the path of the resources folder "with a trailing
/// separator").
fn read_resource(resource_path: &str) -> Result<String, String> {
    use std::io::Read as _;
    if !resource_path.ends_with('/') {
        return Err(format!(
            "resourcePath {resource_path:?} does not end with a separator (FMI 3.0.2 section 2.3.1)"
        ));
    }
    let path = format!("{resource_path}greeting.txt");
    let file = std::fs::File::open(&path).map_err(|e| format!("cannot open {path}: {e}"))?;
    let mut text = String::new();
    file.take(MAX_RESOURCE_BYTES)
        .read_to_string(&mut text)
        .map_err(|e| format!("cannot read {path}: {e}"))?;
    Ok(text.lines().next().unwrap_or("").to_string())
}

/// The text behind a C string argument (empty for null).
///
/// # Safety
/// `p` null or NUL-terminated.
unsafe fn text(p: fmi3String) -> String {
    if p.is_null() {
        String::new()
    } else {
        // SAFETY: NUL-terminated (the caller's contract)
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// fmi3InstantiateCoSimulation: checks the token, reads the resource file; without event mode
/// (the FMU declares none) and never returning early.
///
/// # Safety
/// FMI 3.0.2's contract for the function.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    name: fmi3String,
    token: fmi3String,
    resource_path: fmi3String,
    _visible: fmi3Boolean,
    _logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    _early_return_allowed: fmi3Boolean,
    _required: *const fmi3ValueReference,
    _n_required: usize,
    environment: fmi3InstanceEnvironment,
    log: fmi3LogMessageCallback,
    _intermediate: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let made = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: null or NUL-terminated strings (FMI 3.0.2 section 2.3.1)
        let (name, token, resource_path) =
            unsafe { (text(name), text(token), text(resource_path)) };
        let mut inst = Instance {
            name,
            environment,
            log,
            state: State::Instantiated,
            model: Types::new(String::new()),
            strings: Vec::new(),
            binaries: Vec::new(),
        };
        let checked = if token != model::TOKEN {
            Err(format!(
                "instantiationToken {token:?} is not Types.xml's {}",
                model::TOKEN
            ))
        } else if event_mode_used {
            Err("eventModeUsed: Types declares no event mode (hasEventMode false)".to_string())
        } else {
            read_resource(&resource_path)
        };
        match checked {
            Ok(resource_text) => {
                inst.model = Types::new(resource_text);
                Box::into_raw(Box::new(inst)) as fmi3Instance
            }
            Err(message) => {
                inst.log(
                    fmi3Status_fmi3Error,
                    &format!("fmi3InstantiateCoSimulation: {message}"),
                );
                std::ptr::null_mut()
            }
        }
    }));
    made.unwrap_or(std::ptr::null_mut())
}
const _: fmi3InstantiateCoSimulationTYPE = Some(fmi3InstantiateCoSimulation);

/// No Model Exchange: null.
///
/// # Safety
/// FMI 3.0.2's contract for the function.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    _name: fmi3String,
    _token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    _logging_on: fmi3Boolean,
    _environment: fmi3InstanceEnvironment,
    _log: fmi3LogMessageCallback,
) -> fmi3Instance {
    std::ptr::null_mut()
}
const _: fmi3InstantiateModelExchangeTYPE = Some(fmi3InstantiateModelExchange);

/// No Scheduled Execution: null.
///
/// # Safety
/// FMI 3.0.2's contract for the function.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    _name: fmi3String,
    _token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    _logging_on: fmi3Boolean,
    _environment: fmi3InstanceEnvironment,
    _log: fmi3LogMessageCallback,
    _clock_update: fmi3ClockUpdateCallback,
    _lock: fmi3LockPreemptionCallback,
    _unlock: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    std::ptr::null_mut()
}
const _: fmi3InstantiateScheduledExecutionTYPE = Some(fmi3InstantiateScheduledExecution);

/// fmi3FreeInstance.
///
/// # Safety
/// FMI 3.0.2's contract for the function: `c` null or an instance of this library, freed once.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeInstance(c: fmi3Instance) {
    if !c.is_null() {
        // SAFETY: made by Box::into_raw in fmi3InstantiateCoSimulation, freed once (the
        // importer's contract)
        drop(unsafe { Box::from_raw(c as *mut Instance) });
    }
}
const _: fmi3FreeInstanceTYPE = Some(fmi3FreeInstance);

/// fmi3EnterInitializationMode: the start time.
///
/// # Safety
/// FMI 3.0.2's contract for the function.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    c: fmi3Instance,
    _tolerance_defined: fmi3Boolean,
    _tolerance: fmi3Float64,
    start_time: fmi3Float64,
    _stop_time_defined: fmi3Boolean,
    _stop_time: fmi3Float64,
) -> fmi3Status {
    let f = |inst: &mut Instance| {
        if !start_time.is_finite() {
            return Err(format!("startTime {start_time} is not finite"));
        }
        inst.model.time = start_time;
        inst.state = State::Initialization;
        Ok(())
    };
    // SAFETY: the importer's instance
    unsafe { with(c, "fmi3EnterInitializationMode", &[State::Instantiated], f) }
}
const _: fmi3EnterInitializationModeTYPE = Some(fmi3EnterInitializationMode);

/// fmi3ExitInitializationMode: into Step Mode.
///
/// # Safety
/// FMI 3.0.2's contract for the function.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitInitializationMode(c: fmi3Instance) -> fmi3Status {
    let f = |inst: &mut Instance| {
        inst.state = State::Step;
        Ok(())
    };
    // SAFETY: the importer's instance
    unsafe { with(c, "fmi3ExitInitializationMode", &[State::Initialization], f) }
}
const _: fmi3ExitInitializationModeTYPE = Some(fmi3ExitInitializationMode);

/// fmi3Terminate.
///
/// # Safety
/// FMI 3.0.2's contract for the function.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Terminate(c: fmi3Instance) -> fmi3Status {
    let f = |inst: &mut Instance| {
        inst.state = State::Terminated;
        Ok(())
    };
    // SAFETY: the importer's instance
    unsafe { with(c, "fmi3Terminate", &[State::Initialization, State::Step], f) }
}
const _: fmi3TerminateTYPE = Some(fmi3Terminate);

/// fmi3Reset: the start values again (the resource file's text is kept).
///
/// # Safety
/// FMI 3.0.2's contract for the function.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Reset(c: fmi3Instance) -> fmi3Status {
    let f = |inst: &mut Instance| {
        inst.model = Types::new(std::mem::take(&mut inst.model.resource_text));
        inst.state = State::Instantiated;
        Ok(())
    };
    // SAFETY: the importer's instance
    unsafe { with(c, "fmi3Reset", ANY, f) }
}
const _: fmi3ResetTYPE = Some(fmi3Reset);

/// fmi3DoStep from `t` by `h`: the step always completes (no event, no early return, no
/// request to terminate).
///
/// # Safety
/// FMI 3.0.2's contract for the function.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DoStep(
    c: fmi3Instance,
    t: fmi3Float64,
    h: fmi3Float64,
    _no_set_prior: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    let f = |inst: &mut Instance| {
        if [event_handling_needed, terminate_simulation, early_return]
            .iter()
            .any(|p| p.is_null())
            || last_successful_time.is_null()
        {
            return Err("a null pointer among the output arguments".into());
        }
        if !t.is_finite() {
            return Err(format!("currentCommunicationPoint {t} is not finite"));
        }
        inst.model.time = t;
        inst.model.step(h)?;
        // SAFETY: the importer's output arguments, checked non-null
        unsafe {
            *event_handling_needed = false;
            *terminate_simulation = false;
            *early_return = false;
            *last_successful_time = inst.model.time;
        }
        Ok(())
    };
    // SAFETY: the importer's instance
    unsafe { with(c, "fmi3DoStep", &[State::Step], f) }
}
const _: fmi3DoStepTYPE = Some(fmi3DoStep);

/// fmi3Error, logging that Types does not implement `function`.
///
/// # Safety
/// As [`with`].
unsafe fn refuse(c: fmi3Instance, function: &str) -> fmi3Status {
    let f = |_: &mut Instance| -> Result<(), String> {
        Err("not supported: Types is a Co-Simulation FMU without event mode, clocks, states, derivatives or Model Exchange".into())
    };
    // SAFETY: the caller's contract, passed on
    unsafe { with(c, function, ANY, f) }
}

/// The entry points of what Types does not do (`refuse`), each checked against its typedef.
macro_rules! refused {
    ($($name:ident [$ty:ident] ($($arg:ident: $t:ty),*);)*) => {$(
        #[doc = concat!(stringify!($name), ": not supported (fmi3Error, with the reason logged).")]
        ///
        /// # Safety
        /// FMI 3.0.2's contract for the function.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(c: fmi3Instance $(, $arg: $t)*) -> fmi3Status {
            // SAFETY: the importer's instance
            unsafe { refuse(c, stringify!($name)) }
        }
        const _: $ty = Some($name);
    )*};
}

refused! {
    fmi3GetClock [fmi3GetClockTYPE] (_value_references: *const fmi3ValueReference, _n_value_references: usize, _values: *mut fmi3Clock);
    fmi3SetClock [fmi3SetClockTYPE] (_value_references: *const fmi3ValueReference, _n_value_references: usize, _values: *const fmi3Clock);
    fmi3GetNumberOfVariableDependencies [fmi3GetNumberOfVariableDependenciesTYPE] (_value_reference: fmi3ValueReference, _n_dependencies: *mut usize);
    fmi3GetVariableDependencies [fmi3GetVariableDependenciesTYPE] (_dependent: fmi3ValueReference, _element_indices_of_dependent: *mut usize, _independents: *mut fmi3ValueReference, _element_indices_of_independents: *mut usize, _dependency_kinds: *mut fmi3DependencyKind, _n_dependencies: usize);
    fmi3GetFMUState [fmi3GetFMUStateTYPE] (_f_m_u_state: *mut fmi3FMUState);
    fmi3SetFMUState [fmi3SetFMUStateTYPE] (_f_m_u_state: fmi3FMUState);
    fmi3FreeFMUState [fmi3FreeFMUStateTYPE] (_f_m_u_state: *mut fmi3FMUState);
    fmi3SerializedFMUStateSize [fmi3SerializedFMUStateSizeTYPE] (_f_m_u_state: fmi3FMUState, _size: *mut usize);
    fmi3SerializeFMUState [fmi3SerializeFMUStateTYPE] (_f_m_u_state: fmi3FMUState, _serialized_state: *mut fmi3Byte, _size: usize);
    fmi3DeserializeFMUState [fmi3DeserializeFMUStateTYPE] (_serialized_state: *const fmi3Byte, _size: usize, _f_m_u_state: *mut fmi3FMUState);
    fmi3GetDirectionalDerivative [fmi3GetDirectionalDerivativeTYPE] (_unknowns: *const fmi3ValueReference, _n_unknowns: usize, _knowns: *const fmi3ValueReference, _n_knowns: usize, _seed: *const fmi3Float64, _n_seed: usize, _sensitivity: *mut fmi3Float64, _n_sensitivity: usize);
    fmi3GetAdjointDerivative [fmi3GetAdjointDerivativeTYPE] (_unknowns: *const fmi3ValueReference, _n_unknowns: usize, _knowns: *const fmi3ValueReference, _n_knowns: usize, _seed: *const fmi3Float64, _n_seed: usize, _sensitivity: *mut fmi3Float64, _n_sensitivity: usize);
    fmi3GetIntervalDecimal [fmi3GetIntervalDecimalTYPE] (_value_references: *const fmi3ValueReference, _n_value_references: usize, _intervals: *mut fmi3Float64, _qualifiers: *mut fmi3IntervalQualifier);
    fmi3GetIntervalFraction [fmi3GetIntervalFractionTYPE] (_value_references: *const fmi3ValueReference, _n_value_references: usize, _counters: *mut fmi3UInt64, _resolutions: *mut fmi3UInt64, _qualifiers: *mut fmi3IntervalQualifier);
    fmi3GetShiftDecimal [fmi3GetShiftDecimalTYPE] (_value_references: *const fmi3ValueReference, _n_value_references: usize, _shifts: *mut fmi3Float64);
    fmi3GetShiftFraction [fmi3GetShiftFractionTYPE] (_value_references: *const fmi3ValueReference, _n_value_references: usize, _counters: *mut fmi3UInt64, _resolutions: *mut fmi3UInt64);
    fmi3SetIntervalDecimal [fmi3SetIntervalDecimalTYPE] (_value_references: *const fmi3ValueReference, _n_value_references: usize, _intervals: *const fmi3Float64);
    fmi3SetIntervalFraction [fmi3SetIntervalFractionTYPE] (_value_references: *const fmi3ValueReference, _n_value_references: usize, _counters: *const fmi3UInt64, _resolutions: *const fmi3UInt64);
    fmi3SetShiftDecimal [fmi3SetShiftDecimalTYPE] (_value_references: *const fmi3ValueReference, _n_value_references: usize, _shifts: *const fmi3Float64);
    fmi3SetShiftFraction [fmi3SetShiftFractionTYPE] (_value_references: *const fmi3ValueReference, _n_value_references: usize, _counters: *const fmi3UInt64, _resolutions: *const fmi3UInt64);
    fmi3UpdateDiscreteStates [fmi3UpdateDiscreteStatesTYPE] (_discrete_states_need_update: *mut fmi3Boolean, _terminate_simulation: *mut fmi3Boolean, _nominals_of_continuous_states_changed: *mut fmi3Boolean, _values_of_continuous_states_changed: *mut fmi3Boolean, _next_event_time_defined: *mut fmi3Boolean, _next_event_time: *mut fmi3Float64);
    fmi3CompletedIntegratorStep [fmi3CompletedIntegratorStepTYPE] (_no_set_f_m_u_state_prior_to_current_point: fmi3Boolean, _enter_event_mode: *mut fmi3Boolean, _terminate_simulation: *mut fmi3Boolean);
    fmi3SetTime [fmi3SetTimeTYPE] (_time: fmi3Float64);
    fmi3SetContinuousStates [fmi3SetContinuousStatesTYPE] (_continuous_states: *const fmi3Float64, _n_continuous_states: usize);
    fmi3GetContinuousStateDerivatives [fmi3GetContinuousStateDerivativesTYPE] (_derivatives: *mut fmi3Float64, _n_continuous_states: usize);
    fmi3GetEventIndicators [fmi3GetEventIndicatorsTYPE] (_event_indicators: *mut fmi3Float64, _n_event_indicators: usize);
    fmi3GetContinuousStates [fmi3GetContinuousStatesTYPE] (_continuous_states: *mut fmi3Float64, _n_continuous_states: usize);
    fmi3GetNominalsOfContinuousStates [fmi3GetNominalsOfContinuousStatesTYPE] (_nominals: *mut fmi3Float64, _n_continuous_states: usize);
    fmi3GetNumberOfEventIndicators [fmi3GetNumberOfEventIndicatorsTYPE] (_n_event_indicators: *mut usize);
    fmi3GetNumberOfContinuousStates [fmi3GetNumberOfContinuousStatesTYPE] (_n_continuous_states: *mut usize);
    fmi3GetOutputDerivatives [fmi3GetOutputDerivativesTYPE] (_value_references: *const fmi3ValueReference, _n_value_references: usize, _orders: *const fmi3Int32, _values: *mut fmi3Float64, _n_values: usize);
    fmi3ActivateModelPartition [fmi3ActivateModelPartitionTYPE] (_clock_reference: fmi3ValueReference, _activation_time: fmi3Float64);
    fmi3EnterEventMode [fmi3EnterEventModeTYPE] ();
    fmi3EnterConfigurationMode [fmi3EnterConfigurationModeTYPE] ();
    fmi3ExitConfigurationMode [fmi3ExitConfigurationModeTYPE] ();
    fmi3EvaluateDiscreteStates [fmi3EvaluateDiscreteStatesTYPE] ();
    fmi3EnterContinuousTimeMode [fmi3EnterContinuousTimeModeTYPE] ();
    fmi3EnterStepMode [fmi3EnterStepModeTYPE] ();
}

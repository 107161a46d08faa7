//! The four FMI 2.0 scalar types as one trait, so that the get and set paths of the layer are
//! written once (`Instance::get`, `Instance::set`, the front ends' `get` and `set`) instead of once per
//! type. A type says how its C element maps to the value a model sees and which model method
//! reads or writes it.

use crate::description::Fmi2Type;
use crate::model::{FmuModel, ModelResult, ValueError};
use crate::sys::{fmi2Boolean, fmi2Integer, fmi2Real, fmi2String};
use std::ffi::CString;

/// One FMI 2.0 scalar type.
pub trait FmiType: 'static {
    /// The variable type.
    const TYPE: Fmi2Type;
    /// The element type of the C arrays of fmi2Get<Type> / fmi2Set<Type>.
    type C: Copy;
    /// The value the model reads or writes.
    type Value;
    /// Reads the value through the model's getter of this type.
    fn model_get<M: FmuModel>(m: &mut M, vr: u32) -> ModelResult<Self::Value>;
    /// Writes the value through the model's setter of this type.
    fn model_set<M: FmuModel>(m: &mut M, vr: u32, v: Self::Value) -> ModelResult<()>;
    /// The value as a number for the min/max and finiteness checks (None: not checked).
    fn as_number(v: &Self::Value) -> Option<f64>;
    /// A C element a getter wrote, as a number for the finiteness check (None: not checked).
    fn c_number(_: &Self::C) -> Option<f64> {
        None
    }
    /// A whole fmi2Get<Type> request through the model into `out` (as long as `vrs`, every
    /// reference checked by the caller). The default asks the model per value; Real hands the
    /// request to the model in one call ([`FmuModel::get_reals`]).
    fn model_get_all<M: FmuModel>(
        m: &mut M,
        vrs: &[u32],
        out: &mut [Self::C],
        strings: &mut Vec<CString>,
    ) -> Result<(), ValueError> {
        for (index, (&vr, slot)) in vrs.iter().zip(out).enumerate() {
            let v = Self::model_get(m, vr).map_err(|message| ValueError { index, message })?;
            *slot = Self::encode(v, strings);
        }
        Ok(())
    }
    /// The C element of the independent variable's value `t`, for a type that can hold it
    /// (Real: FMI 3.0 answers `time` through fmi3GetFloat64); None for the others.
    fn time_value(_t: f64) -> Option<Self::C> {
        None
    }
    /// The C element a getter writes. Strings are kept alive in `strings` (the instance's
    /// buffer, cleared at the start of each get) so the pointer stays valid until the next call.
    fn encode(v: Self::Value, strings: &mut Vec<CString>) -> Self::C;
}

/// fmi2Real.
pub struct Real;
/// fmi2Integer.
pub struct Integer;
/// fmi2Boolean.
pub struct Boolean;
/// fmi2String.
pub struct Str;

impl FmiType for Real {
    const TYPE: Fmi2Type = Fmi2Type::Real;
    type C = fmi2Real;
    type Value = f64;
    fn model_get<M: FmuModel>(m: &mut M, vr: u32) -> ModelResult<f64> {
        m.get_real(vr)
    }
    fn model_set<M: FmuModel>(m: &mut M, vr: u32, v: f64) -> ModelResult<()> {
        m.set_real(vr, v)
    }
    fn as_number(v: &f64) -> Option<f64> {
        Some(*v)
    }
    fn c_number(v: &f64) -> Option<f64> {
        Some(*v)
    }
    fn time_value(t: f64) -> Option<f64> {
        Some(t)
    }
    fn model_get_all<M: FmuModel>(
        m: &mut M,
        vrs: &[u32],
        out: &mut [f64],
        _: &mut Vec<CString>,
    ) -> Result<(), ValueError> {
        m.get_reals(vrs, out)
    }
    fn encode(v: f64, _: &mut Vec<CString>) -> fmi2Real {
        v
    }
}

impl FmiType for Integer {
    const TYPE: Fmi2Type = Fmi2Type::Integer;
    type C = fmi2Integer;
    type Value = i32;
    fn model_get<M: FmuModel>(m: &mut M, vr: u32) -> ModelResult<i32> {
        m.get_integer(vr)
    }
    fn model_set<M: FmuModel>(m: &mut M, vr: u32, v: i32) -> ModelResult<()> {
        m.set_integer(vr, v)
    }
    fn as_number(v: &i32) -> Option<f64> {
        Some(*v as f64)
    }
    fn encode(v: i32, _: &mut Vec<CString>) -> fmi2Integer {
        v
    }
}

impl FmiType for Boolean {
    const TYPE: Fmi2Type = Fmi2Type::Boolean;
    type C = fmi2Boolean;
    type Value = bool;
    fn model_get<M: FmuModel>(m: &mut M, vr: u32) -> ModelResult<bool> {
        m.get_boolean(vr)
    }
    fn model_set<M: FmuModel>(m: &mut M, vr: u32, v: bool) -> ModelResult<()> {
        m.set_boolean(vr, v)
    }
    fn as_number(_: &bool) -> Option<f64> {
        None
    }
    fn encode(v: bool, _: &mut Vec<CString>) -> fmi2Boolean {
        v as fmi2Boolean
    }
}

impl FmiType for Str {
    const TYPE: Fmi2Type = Fmi2Type::String;
    type C = fmi2String;
    type Value = String;
    fn model_get<M: FmuModel>(m: &mut M, vr: u32) -> ModelResult<String> {
        m.get_string(vr)
    }
    fn model_set<M: FmuModel>(m: &mut M, vr: u32, v: String) -> ModelResult<()> {
        m.set_string(vr, &v)
    }
    fn as_number(_: &String) -> Option<f64> {
        None
    }
    fn encode(v: String, strings: &mut Vec<CString>) -> fmi2String {
        // An interior NUL cannot be passed through C: cut the string there.
        let cut = v.split('\0').next().unwrap_or_default().to_string();
        let c = CString::new(cut).unwrap_or_default();
        // The CString's heap buffer does not move when the Vec grows, so the pointer stays
        // valid as long as the buffer is not cleared.
        let p = c.as_ptr();
        strings.push(c);
        p
    }
}

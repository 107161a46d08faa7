//! Typed variable handles, resolved once: `system.var::<f64>("plant.theta2")` looks the name up
//! and checks the type; the handle then addresses the variable by component index and value
//! reference, with no string work when it is read or set (`Execution::get` / `set`,
//! `Point::get`). The value type is the handle's type: `f64` for Real, `i32` for Integer,
//! `bool` for Boolean, `String` for String, and for the types FMI 3.0 adds `f32`, `i8`, `u8`,
//! `i16`, `u16`, `u32`, `i64` (also an FMI 3.0 Enumeration), `u64` and `Vec<u8>` (Binary). A
//! handle knows the system it came from, and another system's execution refuses it.

use crate::Causality;
use crate::description::VarType;
use crate::instances::Instances;
use crate::ssp::Value;
use crate::{Error, Result};
use std::marker::PhantomData;
use std::sync::Arc;

mod sealed {
    pub trait Sealed {}
    impl Sealed for f64 {}
    impl Sealed for i32 {}
    impl Sealed for bool {}
    impl Sealed for String {}
    impl Sealed for f32 {}
    impl Sealed for i8 {}
    impl Sealed for u8 {}
    impl Sealed for i16 {}
    impl Sealed for u16 {}
    impl Sealed for u32 {}
    impl Sealed for i64 {}
    impl Sealed for u64 {}
    impl Sealed for Vec<u8> {}
}

/// A value type a variable can have (module documentation).
pub trait Kind: sealed::Sealed + Clone + std::fmt::Debug + Send + Sync + 'static {
    /// The variable type it reads and writes.
    const TYPE: VarType;
    #[doc(hidden)]
    fn get(fmus: &mut Instances<'_>, c: usize, vr: u32) -> Result<Self>;
    #[doc(hidden)]
    fn set(fmus: &mut Instances<'_>, c: usize, vr: u32, value: &Self) -> Result<()>;
    /// The value as the engine's `Value`.
    fn into_value(self) -> Value;
}

impl Kind for f64 {
    const TYPE: VarType = VarType::Real;
    fn get(fmus: &mut Instances<'_>, c: usize, vr: u32) -> Result<Self> {
        let mut x = [0.0];
        fmus.get_real(c, &[vr], &mut x)?;
        Ok(x[0])
    }
    fn set(fmus: &mut Instances<'_>, c: usize, vr: u32, value: &Self) -> Result<()> {
        fmus.set_real(c, &[vr], &[*value])
    }
    fn into_value(self) -> Value {
        Value::Real(self)
    }
}

impl Kind for i32 {
    const TYPE: VarType = VarType::Integer;
    fn get(fmus: &mut Instances<'_>, c: usize, vr: u32) -> Result<Self> {
        let mut x = [0];
        fmus.get_integer(c, &[vr], &mut x)?;
        Ok(x[0])
    }
    fn set(fmus: &mut Instances<'_>, c: usize, vr: u32, value: &Self) -> Result<()> {
        fmus.set_integer(c, &[vr], &[*value])
    }
    fn into_value(self) -> Value {
        Value::Integer(self)
    }
}

impl Kind for bool {
    const TYPE: VarType = VarType::Boolean;
    fn get(fmus: &mut Instances<'_>, c: usize, vr: u32) -> Result<Self> {
        let mut x = [false];
        fmus.get_boolean(c, &[vr], &mut x)?;
        Ok(x[0])
    }
    fn set(fmus: &mut Instances<'_>, c: usize, vr: u32, value: &Self) -> Result<()> {
        fmus.set_boolean(c, &[vr], &[*value])
    }
    fn into_value(self) -> Value {
        Value::Boolean(self)
    }
}

impl Kind for String {
    const TYPE: VarType = VarType::String;
    fn get(fmus: &mut Instances<'_>, c: usize, vr: u32) -> Result<Self> {
        let mut v = fmus.get_string(c, &[vr])?;
        Ok(v.pop().unwrap_or_default())
    }
    fn set(fmus: &mut Instances<'_>, c: usize, vr: u32, value: &Self) -> Result<()> {
        fmus.set_string(c, vr, value)
    }
    fn into_value(self) -> Value {
        Value::String(self)
    }
}

/// The Kind of a type FMI 3.0 adds: read and set as a `Value` of its variant.
macro_rules! fmi3_kind {
    ($t:ty, $variant:ident) => {
        impl Kind for $t {
            const TYPE: VarType = VarType::$variant;
            fn get(fmus: &mut Instances<'_>, c: usize, vr: u32) -> Result<Self> {
                match fmus.value(c, vr, VarType::$variant)? {
                    Value::$variant(x) => Ok(x),
                    other => unreachable!("value() of a {} gave {other:?}", stringify!($variant)),
                }
            }
            fn set(fmus: &mut Instances<'_>, c: usize, vr: u32, value: &Self) -> Result<()> {
                fmus.set(c, vr, &Value::$variant(value.clone()))
            }
            fn into_value(self) -> Value {
                Value::$variant(self)
            }
        }
    };
}

fmi3_kind!(f32, Float32);
fmi3_kind!(i8, Int8);
fmi3_kind!(u8, UInt8);
fmi3_kind!(i16, Int16);
fmi3_kind!(u16, UInt16);
fmi3_kind!(u32, UInt32);
fmi3_kind!(i64, Int64);
fmi3_kind!(u64, UInt64);
fmi3_kind!(Vec<u8>, Binary);

/// A resolved variable of type `T` (module documentation).
pub struct Var<T: Kind> {
    pub(crate) system: u64,
    pub(crate) component: usize,
    pub(crate) vr: u32,
    pub(crate) causality: Causality,
    pub(crate) name: Arc<str>,
    _type: PhantomData<fn() -> T>,
}

// by hand: a derive would ask T: Clone / Debug of the marker, which every Kind is anyway
impl<T: Kind> Clone for Var<T> {
    fn clone(&self) -> Self {
        Var {
            system: self.system,
            component: self.component,
            vr: self.vr,
            causality: self.causality,
            name: Arc::clone(&self.name),
            _type: PhantomData,
        }
    }
}

impl<T: Kind> std::fmt::Debug for Var<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Var<{}>({})", T::TYPE.name(), self.name)
    }
}

impl<T: Kind> Var<T> {
    pub(crate) fn new(
        system: u64,
        component: usize,
        v: &crate::Variable,
        name: &str,
    ) -> Result<Self> {
        if v.ty != T::TYPE {
            return Err(Error::Variable(format!(
                "{name} is a {} variable; the handle asked for a {}",
                v.ty.name(),
                T::TYPE.name()
            )));
        }
        Ok(Var {
            system,
            component,
            vr: v.vr,
            causality: v.causality,
            name: Arc::from(name),
            _type: PhantomData,
        })
    }

    /// `component.variable`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The component's index in the system.
    pub fn component(&self) -> usize {
        self.component
    }

    /// The value reference.
    pub fn value_reference(&self) -> u32 {
        self.vr
    }

    /// The causality as the model declares it.
    pub fn causality(&self) -> Causality {
        self.causality
    }

    /// An error unless the handle comes from the system `id`.
    pub(crate) fn check(&self, id: u64) -> Result<()> {
        if self.system == id {
            Ok(())
        } else {
            Err(Error::Variable(format!(
                "{}: the handle comes from another system",
                self.name
            )))
        }
    }
}

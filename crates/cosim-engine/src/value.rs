//! Values of every type the engine exchanges ([`VarType`]): one value ([`Value`]: a start
//! value, a parameter, a set) and the values of one call of a type FMI 3.0 adds ([`Values`]:
//! what `Slave::get_values` / `set_values` pass). FMI 2.0's four types travel through the
//! slave's typed calls of their own (`get_real`, ...), the others through `Values`.
//!
//! As text (a start value, `--set`, an .ssv value, a CSV cell): numbers in Rust's notation
//! (`1e-3`, `-7`; the integers in their type's range), a Boolean as `true`, `false`, `1` or
//! `0`, a String as it is, a Binary as hexadecimal digits, two per byte (FMI 3.0's start
//! values of Binaries, section 2.4.7.4.6).

use crate::description::VarType;

/// One value of one of the engine's types.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// fmi2Real, fmi3Float64
    Real(f64),
    /// fmi2Integer (and an FMI 2.0 Enumeration), fmi3Int32
    Integer(i32),
    /// fmi2Boolean, fmi3Boolean
    Boolean(bool),
    /// fmi2String, fmi3String
    String(String),
    /// fmi3Float32
    Float32(f32),
    /// fmi3Int8
    Int8(i8),
    /// fmi3UInt8
    UInt8(u8),
    /// fmi3Int16
    Int16(i16),
    /// fmi3UInt16
    UInt16(u16),
    /// fmi3UInt32
    UInt32(u32),
    /// fmi3Int64 (and an FMI 3.0 Enumeration)
    Int64(i64),
    /// fmi3UInt64
    UInt64(u64),
    /// fmi3Binary
    Binary(Vec<u8>),
}

impl Value {
    /// Its type.
    pub fn ty(&self) -> VarType {
        match self {
            Value::Real(_) => VarType::Real,
            Value::Integer(_) => VarType::Integer,
            Value::Boolean(_) => VarType::Boolean,
            Value::String(_) => VarType::String,
            Value::Float32(_) => VarType::Float32,
            Value::Int8(_) => VarType::Int8,
            Value::UInt8(_) => VarType::UInt8,
            Value::Int16(_) => VarType::Int16,
            Value::UInt16(_) => VarType::UInt16,
            Value::UInt32(_) => VarType::UInt32,
            Value::Int64(_) => VarType::Int64,
            Value::UInt64(_) => VarType::UInt64,
            Value::Binary(_) => VarType::Binary,
        }
    }

    /// Whether the value is of type `ty`.
    pub fn fits(&self, ty: VarType) -> bool {
        self.ty() == ty
    }

    /// The value for a variable of type `ty`: itself when it is of that type; the conversions
    /// SSP 1.0's value types need to reach FMI 3.0's (an SSP 1.0 .ssv has Real and Integer
    /// only): an Integer as any integer type that holds it, a Real as a Float32 (rounded to
    /// the nearest, a finite value staying finite). None otherwise.
    pub fn to_type(&self, ty: VarType) -> Option<Value> {
        if self.ty() == ty {
            return Some(self.clone());
        }
        match (self, ty) {
            (Value::Integer(x), _) => {
                let x = i64::from(*x);
                Some(match ty {
                    VarType::Int8 => Value::Int8(x.try_into().ok()?),
                    VarType::UInt8 => Value::UInt8(x.try_into().ok()?),
                    VarType::Int16 => Value::Int16(x.try_into().ok()?),
                    VarType::UInt16 => Value::UInt16(x.try_into().ok()?),
                    VarType::UInt32 => Value::UInt32(x.try_into().ok()?),
                    VarType::Int64 => Value::Int64(x),
                    VarType::UInt64 => Value::UInt64(x.try_into().ok()?),
                    _ => return None,
                })
            }
            (Value::Real(x), VarType::Float32) => {
                let y = *x as f32;
                (y.is_finite() || !x.is_finite()).then_some(Value::Float32(y))
            }
            _ => None,
        }
    }

    /// `text` read as a value of `ty` (module documentation), or None.
    pub fn parse(ty: VarType, text: &str) -> Option<Value> {
        let t = text.trim();
        Some(match ty {
            VarType::Real => Value::Real(t.parse().ok()?),
            VarType::Integer => Value::Integer(t.parse().ok()?),
            VarType::Boolean => Value::Boolean(match t {
                "true" | "1" => true,
                "false" | "0" => false,
                _ => return None,
            }),
            VarType::String => Value::String(text.to_string()),
            VarType::Float32 => Value::Float32(t.parse().ok()?),
            VarType::Int8 => Value::Int8(t.parse().ok()?),
            VarType::UInt8 => Value::UInt8(t.parse().ok()?),
            VarType::Int16 => Value::Int16(t.parse().ok()?),
            VarType::UInt16 => Value::UInt16(t.parse().ok()?),
            VarType::UInt32 => Value::UInt32(t.parse().ok()?),
            VarType::Int64 => Value::Int64(t.parse().ok()?),
            VarType::UInt64 => Value::UInt64(t.parse().ok()?),
            VarType::Binary => Value::Binary(from_hex(t)?),
        })
    }

    /// The value as a number: a Boolean as 0 or 1, the 64-bit integers rounded to the nearest
    /// double beyond 2^53; None for a String or a Binary.
    pub fn as_f64(&self) -> Option<f64> {
        Some(match *self {
            Value::Real(x) => x,
            Value::Integer(x) => f64::from(x),
            Value::Boolean(x) => f64::from(u8::from(x)),
            Value::Float32(x) => f64::from(x),
            Value::Int8(x) => f64::from(x),
            Value::UInt8(x) => f64::from(x),
            Value::Int16(x) => f64::from(x),
            Value::UInt16(x) => f64::from(x),
            Value::UInt32(x) => f64::from(x),
            Value::Int64(x) => x as f64,
            Value::UInt64(x) => x as f64,
            Value::String(_) | Value::Binary(_) => return None,
        })
    }

    /// The value as text that [`Value::parse`] reads back to the same value: the shortest
    /// such text for a float, a Boolean as 1 or 0, a Binary in hexadecimal.
    pub fn to_text(&self) -> String {
        match self {
            Value::Real(x) => ryu::Buffer::new().format(*x).to_string(),
            Value::Float32(x) => ryu::Buffer::new().format(*x).to_string(),
            Value::Boolean(x) => if *x { "1" } else { "0" }.to_string(),
            Value::String(s) => s.clone(),
            Value::Binary(b) => to_hex(b),
            Value::Integer(x) => x.to_string(),
            Value::Int8(x) => x.to_string(),
            Value::UInt8(x) => x.to_string(),
            Value::Int16(x) => x.to_string(),
            Value::UInt16(x) => x.to_string(),
            Value::UInt32(x) => x.to_string(),
            Value::Int64(x) => x.to_string(),
            Value::UInt64(x) => x.to_string(),
        }
    }
}

/// Hexadecimal digits, two per byte (either case), as bytes; None for anything else.
pub fn from_hex(text: &str) -> Option<Vec<u8>> {
    let t = text.as_bytes();
    if !t.len().is_multiple_of(2) {
        return None;
    }
    let digit = |c: u8| (c as char).to_digit(16).map(|d| d as u8);
    t.chunks(2)
        .map(|p| Some(digit(p[0])? << 4 | digit(p[1])?))
        .collect()
}

/// Bytes as lowercase hexadecimal digits, two per byte.
pub fn to_hex(bytes: &[u8]) -> String {
    use std::fmt::Write as _;
    let mut s = String::with_capacity(2 * bytes.len());
    for b in bytes {
        let _ = write!(s, "{b:02x}");
    }
    s
}

/// The values of one get or set of a type FMI 3.0 adds, one per value reference; the variant
/// is the type.
#[derive(Clone, Debug, PartialEq)]
pub enum Values {
    /// fmi3Float32
    Float32(Vec<f32>),
    /// fmi3Int8
    Int8(Vec<i8>),
    /// fmi3UInt8
    UInt8(Vec<u8>),
    /// fmi3Int16
    Int16(Vec<i16>),
    /// fmi3UInt16
    UInt16(Vec<u16>),
    /// fmi3UInt32
    UInt32(Vec<u32>),
    /// fmi3Int64
    Int64(Vec<i64>),
    /// fmi3UInt64
    UInt64(Vec<u64>),
    /// fmi3Binary
    Binary(Vec<Vec<u8>>),
}

impl Values {
    /// `n` zeros (empty Binaries) of `ty`; None for FMI 2.0's four types, which have calls of
    /// their own.
    pub fn zeros(ty: VarType, n: usize) -> Option<Values> {
        Some(match ty {
            VarType::Float32 => Values::Float32(vec![0.0; n]),
            VarType::Int8 => Values::Int8(vec![0; n]),
            VarType::UInt8 => Values::UInt8(vec![0; n]),
            VarType::Int16 => Values::Int16(vec![0; n]),
            VarType::UInt16 => Values::UInt16(vec![0; n]),
            VarType::UInt32 => Values::UInt32(vec![0; n]),
            VarType::Int64 => Values::Int64(vec![0; n]),
            VarType::UInt64 => Values::UInt64(vec![0; n]),
            VarType::Binary => Values::Binary(vec![Vec::new(); n]),
            _ => return None,
        })
    }

    /// The one value `v` (None for FMI 2.0's four types).
    pub fn of(v: &Value) -> Option<Values> {
        Some(match v {
            Value::Float32(x) => Values::Float32(vec![*x]),
            Value::Int8(x) => Values::Int8(vec![*x]),
            Value::UInt8(x) => Values::UInt8(vec![*x]),
            Value::Int16(x) => Values::Int16(vec![*x]),
            Value::UInt16(x) => Values::UInt16(vec![*x]),
            Value::UInt32(x) => Values::UInt32(vec![*x]),
            Value::Int64(x) => Values::Int64(vec![*x]),
            Value::UInt64(x) => Values::UInt64(vec![*x]),
            Value::Binary(x) => Values::Binary(vec![x.clone()]),
            _ => return None,
        })
    }

    /// Their type.
    pub fn ty(&self) -> VarType {
        match self {
            Values::Float32(_) => VarType::Float32,
            Values::Int8(_) => VarType::Int8,
            Values::UInt8(_) => VarType::UInt8,
            Values::Int16(_) => VarType::Int16,
            Values::UInt16(_) => VarType::UInt16,
            Values::UInt32(_) => VarType::UInt32,
            Values::Int64(_) => VarType::Int64,
            Values::UInt64(_) => VarType::UInt64,
            Values::Binary(_) => VarType::Binary,
        }
    }

    /// How many.
    pub fn len(&self) -> usize {
        match self {
            Values::Float32(v) => v.len(),
            Values::Int8(v) => v.len(),
            Values::UInt8(v) => v.len(),
            Values::Int16(v) => v.len(),
            Values::UInt16(v) => v.len(),
            Values::UInt32(v) => v.len(),
            Values::Int64(v) => v.len(),
            Values::UInt64(v) => v.len(),
            Values::Binary(v) => v.len(),
        }
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Value `k` (None past the end).
    pub fn get(&self, k: usize) -> Option<Value> {
        Some(match self {
            Values::Float32(v) => Value::Float32(*v.get(k)?),
            Values::Int8(v) => Value::Int8(*v.get(k)?),
            Values::UInt8(v) => Value::UInt8(*v.get(k)?),
            Values::Int16(v) => Value::Int16(*v.get(k)?),
            Values::UInt16(v) => Value::UInt16(*v.get(k)?),
            Values::UInt32(v) => Value::UInt32(*v.get(k)?),
            Values::Int64(v) => Value::Int64(*v.get(k)?),
            Values::UInt64(v) => Value::UInt64(*v.get(k)?),
            Values::Binary(v) => Value::Binary(v.get(k)?.clone()),
        })
    }

    /// Makes them `n` values of their type (zeros where new).
    pub fn resize(&mut self, n: usize) {
        match self {
            Values::Float32(v) => v.resize(n, 0.0),
            Values::Int8(v) => v.resize(n, 0),
            Values::UInt8(v) => v.resize(n, 0),
            Values::Int16(v) => v.resize(n, 0),
            Values::UInt16(v) => v.resize(n, 0),
            Values::UInt32(v) => v.resize(n, 0),
            Values::Int64(v) => v.resize(n, 0),
            Values::UInt64(v) => v.resize(n, 0),
            Values::Binary(v) => v.resize(n, Vec::new()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every type reads its own text back, and text outside a type's range is refused.
    #[test]
    fn every_type_reads_back_its_own_text_and_refuses_what_it_cannot_hold() {
        let samples = [
            Value::Real(-1.25e-7),
            Value::Integer(-2_147_483_648),
            Value::Boolean(true),
            Value::String(" a, \"b\" ".into()),
            Value::Float32(0.1),
            Value::Int8(-128),
            Value::UInt8(255),
            Value::Int16(-32768),
            Value::UInt16(65535),
            Value::UInt32(4_294_967_295),
            Value::Int64(i64::MIN),
            Value::UInt64(u64::MAX),
            Value::Binary(vec![0x66, 0x6f, 0x00, 0xff]),
        ];
        for v in &samples {
            assert_eq!(
                Value::parse(v.ty(), &v.to_text()).as_ref(),
                Some(v),
                "{v:?}"
            );
            assert!(v.fits(v.ty()));
        }
        assert_eq!(VarType::ALL.len(), samples.len());
        assert_eq!(Value::Float32(0.1).to_text(), "0.1"); // the float's own shortest text
        assert_eq!(Value::Binary(b"foo".to_vec()).to_text(), "666f6f");
        assert_eq!(
            Value::parse(VarType::Binary, "666F6F"),
            Some(Value::Binary(b"foo".to_vec()))
        );
        for (ty, text) in [
            (VarType::Int8, "128"),
            (VarType::UInt8, "-1"),
            (VarType::UInt16, "65536"),
            (VarType::UInt32, "4294967296"),
            (VarType::UInt64, "18446744073709551616"),
            (VarType::Integer, "1.5"),
            (VarType::Boolean, "yes"),
            (VarType::Binary, "abc"),
            (VarType::Binary, "zz"),
        ] {
            assert_eq!(Value::parse(ty, text), None, "{ty:?} {text}");
        }
        // SSP 1.0's Integer and Real reach FMI 3.0's types where the value fits
        assert_eq!(
            Value::Integer(-1).to_type(VarType::Int8),
            Some(Value::Int8(-1))
        );
        assert_eq!(Value::Integer(-1).to_type(VarType::UInt64), None);
        assert_eq!(Value::Integer(300).to_type(VarType::UInt8), None);
        assert_eq!(
            Value::Integer(7).to_type(VarType::Int64),
            Some(Value::Int64(7))
        );
        assert_eq!(
            Value::Real(0.1).to_type(VarType::Float32),
            Some(Value::Float32(0.1))
        );
        assert_eq!(Value::Real(1e300).to_type(VarType::Float32), None);
        assert_eq!(Value::Integer(1).to_type(VarType::Real), None);
        assert_eq!(Value::Real(1.0).to_type(VarType::Integer), None);
        assert_eq!(
            Value::UInt64(u64::MAX).as_f64(),
            Some(18446744073709551615.0)
        );
        assert_eq!(Value::String("1".into()).as_f64(), None);
    }

    #[test]
    fn values_hold_one_type_and_give_back_each_value() {
        for &ty in VarType::ALL {
            match Values::zeros(ty, 2) {
                None => assert!(ty.is_fmi2(), "{ty:?}"),
                Some(v) => {
                    assert_eq!((v.ty(), v.len()), (ty, 2));
                    let first = v.get(0).unwrap();
                    assert_eq!(first.ty(), ty);
                    assert_eq!(Values::of(&first).unwrap().ty(), ty);
                    assert_eq!(v.get(2), None);
                }
            }
        }
        let mut v = Values::of(&Value::UInt64(u64::MAX)).unwrap();
        v.resize(3);
        assert_eq!(v, Values::UInt64(vec![u64::MAX, 0, 0]));
        assert_eq!(Values::of(&Value::Real(1.0)), None);
    }
}

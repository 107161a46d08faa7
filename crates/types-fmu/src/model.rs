//! The Types model, with no FMI in it: a pair of variables (an input and an output) of every
//! FMI 3.0 type but Clock, an Enumeration, a String parameter, a fixed-size array input, an
//! array output sized by a structural parameter, a matrix output, and a String output read
//! from a resource file. `Types.xml` declares the same variables (a test checks the two agree).
//!
//! After `k` completed steps each output is its input moved by `k`, so that a recording tells
//! the steps apart and an importer that mixes up types, widths, elements or the order of an
//! array's elements is caught:
//!
//! - a number: `input + k` (integers wrap in their type, so the ends of each range are met);
//! - a Boolean: `input` flipped at every step; an Enumeration (items 1, 2, 3): `input` moved
//!   `k` items on, cyclically;
//! - a String: `"<String_parameter>:<input>#<k>"`; a Binary: the input's bytes and then `k`
//!   as one byte (mod 256);
//! - `Float64_array_output[i] = 2 Float64_array_input[i] + k`;
//!   `Int32_matrix_output[i,j] = 10 i + j + k` (1-based i, j);
//! - `resource_text`: the first line of `resources/greeting.txt`, read at instantiation.

/// The instantiation token of Types.xml.
pub const TOKEN: &str = "{7f1c2a9e-3b4d-4e5f-8a6b-9c0d1e2f3a4b}";

/// The size of the array output, the structural parameter `n` (fixed: the FMU has no
/// Configuration Mode, so it cannot change).
pub const N: usize = 3;

/// The value references of Types.xml.
#[allow(missing_docs)]
pub mod vr {
    pub const TIME: u32 = 0;
    pub const FLOAT32_INPUT: u32 = 1;
    pub const FLOAT32_OUTPUT: u32 = 2;
    pub const FLOAT64_INPUT: u32 = 3;
    pub const FLOAT64_OUTPUT: u32 = 4;
    pub const INT8_INPUT: u32 = 5;
    pub const INT8_OUTPUT: u32 = 6;
    pub const UINT8_INPUT: u32 = 7;
    pub const UINT8_OUTPUT: u32 = 8;
    pub const INT16_INPUT: u32 = 9;
    pub const INT16_OUTPUT: u32 = 10;
    pub const UINT16_INPUT: u32 = 11;
    pub const UINT16_OUTPUT: u32 = 12;
    pub const INT32_INPUT: u32 = 13;
    pub const INT32_OUTPUT: u32 = 14;
    pub const UINT32_INPUT: u32 = 15;
    pub const UINT32_OUTPUT: u32 = 16;
    pub const INT64_INPUT: u32 = 17;
    pub const INT64_OUTPUT: u32 = 18;
    pub const UINT64_INPUT: u32 = 19;
    pub const UINT64_OUTPUT: u32 = 20;
    pub const BOOLEAN_INPUT: u32 = 21;
    pub const BOOLEAN_OUTPUT: u32 = 22;
    pub const STRING_INPUT: u32 = 23;
    pub const STRING_OUTPUT: u32 = 24;
    pub const BINARY_INPUT: u32 = 25;
    pub const BINARY_OUTPUT: u32 = 26;
    pub const ENUMERATION_INPUT: u32 = 27;
    pub const ENUMERATION_OUTPUT: u32 = 28;
    pub const STRING_PARAMETER: u32 = 29;
    pub const N: u32 = 30;
    pub const FLOAT64_ARRAY_INPUT: u32 = 31;
    pub const FLOAT64_ARRAY_OUTPUT: u32 = 32;
    pub const INT32_MATRIX_OUTPUT: u32 = 33;
    pub const RESOURCE_TEXT: u32 = 34;
}

/// What a get or set of a variable can go wrong with: the message names the value reference.
pub type Result<T> = std::result::Result<T, String>;

/// The model's state.
#[derive(Clone, Debug)]
pub struct Types {
    pub time: f64,
    /// Completed steps.
    pub k: u64,
    pub float32: f32,
    pub float64: f64,
    pub int8: i8,
    pub uint8: u8,
    pub int16: i16,
    pub uint16: u16,
    pub int32: i32,
    pub uint32: u32,
    pub int64: i64,
    pub uint64: u64,
    pub boolean: bool,
    pub string: String,
    pub binary: Vec<u8>,
    pub enumeration: i64,
    pub string_parameter: String,
    pub array: [f64; N],
    pub resource_text: String,
}

impl Types {
    /// The start values of Types.xml, and the resource file's first line.
    pub fn new(resource_text: String) -> Self {
        Types {
            time: 0.0,
            k: 0,
            float32: 0.5,
            float64: 0.25,
            int8: -100,
            uint8: 200,
            int16: -30000,
            uint16: 60000,
            int32: -2_000_000_000,
            uint32: 4_000_000_000,
            int64: -9_000_000_000_000_000_000,
            uint64: 18_446_744_073_709_551_610,
            boolean: false,
            string: "hello".into(),
            binary: b"foo".to_vec(),
            enumeration: 1,
            string_parameter: "p".into(),
            array: [1.0, 2.0, 3.0],
            resource_text,
        }
    }

    /// One step of `h` (> 0, finite).
    pub fn step(&mut self, h: f64) -> Result<()> {
        if !(h.is_finite() && h > 0.0) {
            return Err(format!("the step size must be finite and > 0, got {h}"));
        }
        self.time += h;
        self.k += 1;
        Ok(())
    }

    /// How many values the variable `vr` has (an array its elements), None if no variable of
    /// the type `ty` has it.
    pub fn len(vr: u32, ty: Ty) -> Option<usize> {
        let (t, n) = match vr {
            vr::TIME | vr::FLOAT64_INPUT | vr::FLOAT64_OUTPUT => (Ty::Float64, 1),
            vr::FLOAT64_ARRAY_INPUT | vr::FLOAT64_ARRAY_OUTPUT => (Ty::Float64, N),
            vr::FLOAT32_INPUT | vr::FLOAT32_OUTPUT => (Ty::Float32, 1),
            vr::INT8_INPUT | vr::INT8_OUTPUT => (Ty::Int8, 1),
            vr::UINT8_INPUT | vr::UINT8_OUTPUT => (Ty::UInt8, 1),
            vr::INT16_INPUT | vr::INT16_OUTPUT => (Ty::Int16, 1),
            vr::UINT16_INPUT | vr::UINT16_OUTPUT => (Ty::UInt16, 1),
            vr::INT32_INPUT | vr::INT32_OUTPUT => (Ty::Int32, 1),
            vr::INT32_MATRIX_OUTPUT => (Ty::Int32, 6),
            vr::UINT32_INPUT | vr::UINT32_OUTPUT => (Ty::UInt32, 1),
            vr::INT64_INPUT | vr::INT64_OUTPUT => (Ty::Int64, 1),
            vr::ENUMERATION_INPUT | vr::ENUMERATION_OUTPUT => (Ty::Int64, 1),
            vr::UINT64_INPUT | vr::UINT64_OUTPUT | vr::N => (Ty::UInt64, 1),
            vr::BOOLEAN_INPUT | vr::BOOLEAN_OUTPUT => (Ty::Boolean, 1),
            vr::STRING_INPUT | vr::STRING_OUTPUT | vr::STRING_PARAMETER | vr::RESOURCE_TEXT => {
                (Ty::String, 1)
            }
            vr::BINARY_INPUT | vr::BINARY_OUTPUT => (Ty::Binary, 1),
            _ => return None,
        };
        (t == ty).then_some(n)
    }

    /// The values of the Float64 `vr`.
    pub fn get_f64(&self, vr: u32, out: &mut Vec<f64>) {
        let k = self.k as f64;
        match vr {
            vr::TIME => out.push(self.time),
            vr::FLOAT64_INPUT => out.push(self.float64),
            vr::FLOAT64_OUTPUT => out.push(self.float64 + k),
            vr::FLOAT64_ARRAY_INPUT => out.extend(self.array),
            vr::FLOAT64_ARRAY_OUTPUT => out.extend(self.array.map(|x| 2.0 * x + k)),
            _ => {}
        }
    }

    /// The values of the Int32 `vr`.
    pub fn get_i32(&self, vr: u32, out: &mut Vec<i32>) {
        match vr {
            vr::INT32_INPUT => out.push(self.int32),
            vr::INT32_OUTPUT => out.push(self.int32.wrapping_add(self.k as i32)),
            vr::INT32_MATRIX_OUTPUT => {
                for i in 1..=2 {
                    for j in 1..=3 {
                        out.push(10 * i + j + self.k as i32);
                    }
                }
            }
            _ => {}
        }
    }

    /// The values of the Int64 `vr` (an Enumeration too).
    pub fn get_i64(&self, vr: u32, out: &mut Vec<i64>) {
        match vr {
            vr::INT64_INPUT => out.push(self.int64),
            vr::INT64_OUTPUT => out.push(self.int64.wrapping_add(self.k as i64)),
            vr::ENUMERATION_INPUT => out.push(self.enumeration),
            vr::ENUMERATION_OUTPUT => {
                out.push((self.enumeration - 1 + (self.k % 3) as i64).rem_euclid(3) + 1)
            }
            _ => {}
        }
    }

    /// The values of the UInt64 `vr`.
    pub fn get_u64(&self, vr: u32, out: &mut Vec<u64>) {
        match vr {
            vr::UINT64_INPUT => out.push(self.uint64),
            vr::UINT64_OUTPUT => out.push(self.uint64.wrapping_add(self.k)),
            vr::N => out.push(N as u64),
            _ => {}
        }
    }

    /// The Boolean `vr`.
    pub fn get_bool(&self, vr: u32) -> bool {
        match vr {
            vr::BOOLEAN_OUTPUT => self.boolean ^ (self.k % 2 == 1),
            _ => self.boolean,
        }
    }

    /// The String `vr`.
    pub fn get_string(&self, vr: u32) -> String {
        match vr {
            vr::STRING_INPUT => self.string.clone(),
            vr::STRING_OUTPUT => format!("{}:{}#{}", self.string_parameter, self.string, self.k),
            vr::STRING_PARAMETER => self.string_parameter.clone(),
            _ => self.resource_text.clone(),
        }
    }

    /// The Binary `vr`.
    pub fn get_binary(&self, vr: u32) -> Vec<u8> {
        let mut b = self.binary.clone();
        if vr == vr::BINARY_OUTPUT {
            b.push((self.k % 256) as u8);
        }
        b
    }

    /// Whether `vr` may be set now: an input always, the String parameter before the end of
    /// initialisation (`initialized` false); outputs, `time` and the structural parameter
    /// never (no Configuration Mode).
    pub fn settable(vr: u32, initialized: bool) -> Result<()> {
        match vr {
            vr::STRING_PARAMETER if initialized => Err(format!(
                "value reference {vr} (String_parameter) is fixed: set only before initialisation ends"
            )),
            vr::N => Err(format!(
                "value reference {vr} (n) is a structural parameter: this FMU has no Configuration Mode"
            )),
            vr::FLOAT32_INPUT
            | vr::FLOAT64_INPUT
            | vr::INT8_INPUT
            | vr::UINT8_INPUT
            | vr::INT16_INPUT
            | vr::UINT16_INPUT
            | vr::INT32_INPUT
            | vr::UINT32_INPUT
            | vr::INT64_INPUT
            | vr::UINT64_INPUT
            | vr::BOOLEAN_INPUT
            | vr::STRING_INPUT
            | vr::BINARY_INPUT
            | vr::ENUMERATION_INPUT
            | vr::STRING_PARAMETER
            | vr::FLOAT64_ARRAY_INPUT => Ok(()),
            _ => Err(format!(
                "value reference {vr} is not an input or a parameter"
            )),
        }
    }

    /// Sets the Enumeration input: one of its items 1, 2, 3.
    pub fn set_enumeration(&mut self, x: i64) -> Result<()> {
        if !(1..=3).contains(&x) {
            return Err(format!(
                "{x} is no item of Option (1, 2, 3) for Enumeration_input"
            ));
        }
        self.enumeration = x;
        Ok(())
    }
}

/// The FMI 3.0 types of the model's variables.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum Ty {
    Float32,
    Float64,
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Boolean,
    String,
    Binary,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_output_is_its_input_moved_by_the_steps() {
        let mut m = Types::new("hi".into());
        m.step(0.5).unwrap();
        m.step(0.5).unwrap();
        m.step(0.5).unwrap();
        let mut f = Vec::new();
        m.get_f64(vr::FLOAT64_ARRAY_OUTPUT, &mut f);
        assert_eq!(f, [5.0, 7.0, 9.0]);
        let mut i = Vec::new();
        m.get_i32(vr::INT32_MATRIX_OUTPUT, &mut i);
        assert_eq!(i, [14, 15, 16, 24, 25, 26]);
        let mut u = Vec::new();
        m.get_u64(vr::UINT64_OUTPUT, &mut u);
        assert_eq!(u, [18_446_744_073_709_551_613]);
        for _ in 0..3 {
            m.step(0.5).unwrap();
        }
        let mut u = Vec::new();
        m.get_u64(vr::UINT64_OUTPUT, &mut u);
        assert_eq!(u, [0], "wraps");
        let mut e = Vec::new();
        m.get_i64(vr::ENUMERATION_OUTPUT, &mut e);
        assert_eq!(e, [1], "6 steps: round the 3 items twice");
        assert!(m.get_bool(vr::BOOLEAN_OUTPUT) == m.boolean);
        assert_eq!(m.get_string(vr::STRING_OUTPUT), "p:hello#6");
        assert_eq!(m.get_binary(vr::BINARY_OUTPUT), b"foo\x06");
        assert_eq!(m.time, 3.0);
        assert!(m.step(0.0).is_err() && m.step(f64::NAN).is_err());
        assert!(m.set_enumeration(4).is_err() && m.set_enumeration(3).is_ok());
        assert_eq!(Types::len(vr::FLOAT64_ARRAY_OUTPUT, Ty::Float64), Some(3));
        assert_eq!(Types::len(vr::FLOAT64_ARRAY_OUTPUT, Ty::Float32), None);
        assert!(Types::settable(vr::N, false).is_err());
        assert!(Types::settable(vr::STRING_PARAMETER, true).is_err());
        assert!(Types::settable(vr::STRING_PARAMETER, false).is_ok());
        assert!(Types::settable(vr::UINT8_OUTPUT, false).is_err());
    }
}

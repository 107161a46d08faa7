//! Values in the payload of DAT_input_output and CFG_parameter (section 3.3.7.8): the values
//! of a data id back to back in the order of their positions, each in its data type's
//! little-endian form. Values travel through this crate as f64, which holds every value of
//! the types supported here exactly: float64 (bit for bit, NaN payloads included), float32,
//! and the integer types up to 32 bits. The 64-bit integers, String and Binary are refused
//! at configuration (NOT supported: INVALID_SOURCE_DATA_TYPE).

use crate::ids::{DataType, ErrorCode};

/// Whether a data type can be carried by this crate.
pub fn supported(t: DataType) -> bool {
    use DataType::*;
    matches!(
        t,
        Uint8 | Uint16 | Uint32 | Int8 | Int16 | Int32 | Float32 | Float64
    )
}

/// Appends `x` in the wire form of `t`. Integers are rounded toward zero and saturated to
/// the type's range (a NaN becomes 0): the encoder never fails.
pub fn put(out: &mut Vec<u8>, t: DataType, x: f64) {
    use DataType::*;
    match t {
        Float64 => out.extend_from_slice(&x.to_le_bytes()),
        Float32 => out.extend_from_slice(&(x as f32).to_le_bytes()),
        Uint8 => out.push(x as u8),
        Int8 => out.push((x as i8) as u8),
        Uint16 => out.extend_from_slice(&(x as u16).to_le_bytes()),
        Int16 => out.extend_from_slice(&(x as i16).to_le_bytes()),
        Uint32 => out.extend_from_slice(&(x as u32).to_le_bytes()),
        Int32 => out.extend_from_slice(&(x as i32).to_le_bytes()),
        Uint64 | Int64 | String | Binary => {}
    }
}

/// Reads values of the types `types` from `bytes`, which must hold exactly that many bytes.
pub fn read(types: &[DataType], bytes: &[u8]) -> Result<Vec<f64>, ErrorCode> {
    let need: usize = types
        .iter()
        .map(|t| {
            t.size()
                .filter(|_| supported(*t))
                .ok_or(ErrorCode::InvalidSourceDataType)
        })
        .sum::<Result<usize, _>>()?;
    if bytes.len() != need {
        return Err(ErrorCode::InvalidLength);
    }
    let mut at = 0;
    let mut out = Vec::with_capacity(types.len());
    for &t in types {
        let n = t.size().unwrap_or(0);
        let b = &bytes[at..at + n];
        at += n;
        let arr = |k: usize| -> [u8; 8] {
            let mut a = [0u8; 8];
            a[..k].copy_from_slice(&b[..k]);
            a
        };
        use DataType::*;
        let x = match t {
            Float64 => f64::from_le_bytes(arr(8)),
            Float32 => f32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64,
            Uint8 => b[0] as f64,
            Int8 => (b[0] as i8) as f64,
            Uint16 => u16::from_le_bytes([b[0], b[1]]) as f64,
            Int16 => i16::from_le_bytes([b[0], b[1]]) as f64,
            Uint32 => u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64,
            Int32 => i32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64,
            Uint64 | Int64 | String | Binary => return Err(ErrorCode::InvalidSourceDataType),
        };
        out.push(x);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn float64_travels_bit_for_bit_and_integers_exactly() {
        let xs = [
            0.1,
            -0.0,
            f64::MIN_POSITIVE,
            1e308,
            f64::from_bits(0x7ff8_0000_dead_beef),
        ];
        let mut b = Vec::new();
        for &x in &xs {
            put(&mut b, DataType::Float64, x);
        }
        let back = read(&[DataType::Float64; 5], &b).unwrap();
        for (x, y) in xs.iter().zip(&back) {
            assert_eq!(x.to_bits(), y.to_bits());
        }
        let types = [
            DataType::Int32,
            DataType::Uint8,
            DataType::Int16,
            DataType::Float32,
        ];
        let mut b = Vec::new();
        for (t, x) in types.iter().zip([-7.0, 255.0, -300.0, 0.5]) {
            put(&mut b, *t, x);
        }
        assert_eq!(b.len(), 4 + 1 + 2 + 4);
        assert_eq!(read(&types, &b).unwrap(), vec![-7.0, 255.0, -300.0, 0.5]);
        // saturation, not wrap-around
        let mut b = Vec::new();
        put(&mut b, DataType::Uint8, 300.0);
        assert_eq!(b, [255]);
    }

    #[test]
    fn the_supported_types_are_those_an_f64_holds_exactly() {
        use DataType::*;
        for t in [Uint8, Uint16, Uint32, Int8, Int16, Int32, Float32, Float64] {
            assert!(supported(t), "{t:?}");
        }
        for t in [Uint64, Int64, String, Binary] {
            assert!(!supported(t), "{t:?}");
        }
    }

    #[test]
    fn wrong_lengths_and_unsupported_types_are_refused() {
        assert_eq!(
            read(&[DataType::Float64], &[0; 7]),
            Err(ErrorCode::InvalidLength)
        );
        assert_eq!(
            read(&[DataType::Float64], &[0; 9]),
            Err(ErrorCode::InvalidLength)
        );
        assert_eq!(
            read(&[DataType::Int64], &[0; 8]),
            Err(ErrorCode::InvalidSourceDataType)
        );
        assert_eq!(read(&[], &[]), Ok(vec![]));
    }
}

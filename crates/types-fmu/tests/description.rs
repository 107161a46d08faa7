//! Types.xml describes the model of src/model.rs: every variable's value reference has the
//! declared type and size there, every input starts at the model's start value, and every
//! value reference of the model is declared.

use model_description::VarType;
use types_fmu::model::{Ty, Types, vr};

fn ty(t: VarType) -> Ty {
    match t {
        VarType::Real => Ty::Float64,
        VarType::Integer => Ty::Int32,
        VarType::Float32 => Ty::Float32,
        VarType::Int8 => Ty::Int8,
        VarType::UInt8 => Ty::UInt8,
        VarType::Int16 => Ty::Int16,
        VarType::UInt16 => Ty::UInt16,
        VarType::UInt32 => Ty::UInt32,
        VarType::Int64 => Ty::Int64,
        VarType::UInt64 => Ty::UInt64,
        VarType::Boolean => Ty::Boolean,
        VarType::String => Ty::String,
        VarType::Binary => Ty::Binary,
    }
}

#[test]
fn the_description_is_the_model() {
    let xml = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/Types.xml")).unwrap();
    let md = model_description::parse_fmi3(&xml).unwrap();
    assert!(md.unsupported.is_empty(), "{:?}", md.unsupported);
    assert_eq!(md.guid, types_fmu::model::TOKEN);
    let m = Types::new(String::new());
    let mut declared = std::collections::BTreeSet::new();
    for v in &md.variables {
        declared.insert(v.vr);
        let len = v.array.map_or(1, |a| a.len);
        assert_eq!(Types::len(v.vr, ty(v.ty)), Some(len), "{}", v.name);
        let Some(start) = &v.start else { continue };
        let got = match v.vr {
            vr::FLOAT32_INPUT => m.float32.to_string(),
            vr::FLOAT64_INPUT => m.float64.to_string(),
            vr::INT8_INPUT => m.int8.to_string(),
            vr::UINT8_INPUT => m.uint8.to_string(),
            vr::INT16_INPUT => m.int16.to_string(),
            vr::UINT16_INPUT => m.uint16.to_string(),
            vr::INT32_INPUT => m.int32.to_string(),
            vr::UINT32_INPUT => m.uint32.to_string(),
            vr::INT64_INPUT => m.int64.to_string(),
            vr::UINT64_INPUT => m.uint64.to_string(),
            vr::BOOLEAN_INPUT => m.boolean.to_string(),
            vr::STRING_INPUT => m.string.clone(),
            vr::BINARY_INPUT => m.binary.iter().map(|b| format!("{b:02x}")).collect(),
            vr::ENUMERATION_INPUT => m.enumeration.to_string(),
            vr::STRING_PARAMETER => m.string_parameter.clone(),
            vr::N => types_fmu::model::N.to_string(),
            vr::FLOAT64_ARRAY_INPUT => m.array[v.array.unwrap().index].to_string(),
            other => panic!("{} (vr {other}) has a start value", v.name),
        };
        assert_eq!(&got, start, "{}", v.name);
    }
    assert_eq!(declared, (vr::TIME..=vr::RESOURCE_TEXT).collect());
    // every output is in ModelStructure, an array's once per element
    let outputs = md
        .variables
        .iter()
        .filter(|v| v.causality == model_description::Causality::Output)
        .count();
    assert_eq!(md.outputs.len(), outputs);
    assert_eq!(outputs, 14 + 3 + 6 + 1);
}

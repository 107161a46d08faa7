//! Every FMI 3.0 type but Clock through the engine, on the test FMU Types (crates/types-fmu,
//! written straight against the FMI 3.0 C API): exchanged over connections of equal types,
//! read and set by typed handles and from text, recorded into CSV (exact text) and Parquet
//! (the type kept), arrays as one variable per element, the resource file read through the
//! resource path. Each output of Types is its input moved by the completed steps k
//! (crates/types-fmu/src/model.rs), so every value below is known exactly.

use cosim_engine::{Execution, Output, Recorder, System, SystemBuilder, Value, VarType};
use std::path::PathBuf;
use std::sync::Arc;

const H: f64 = 0.1;

fn types() -> PathBuf {
    test_support::test_fmu3("Types")
}

/// Outputs of `a` into the inputs of `b`, every type (and an array element into another).
fn pair() -> Arc<System> {
    let mut s = SystemBuilder::new("types-pair");
    s.add_fmu("a", &types()).unwrap();
    s.add_fmu("b", &types()).unwrap();
    for t in [
        "Float32",
        "Float64",
        "Int8",
        "UInt8",
        "Int16",
        "UInt16",
        "Int32",
        "UInt32",
        "Int64",
        "UInt64",
        "Boolean",
        "String",
        "Binary",
        "Enumeration",
    ] {
        s.connect(&format!("a.{t}_output"), &format!("b.{t}_input"))
            .unwrap_or_else(|e| panic!("{t}: {e}"));
    }
    s.connect("a.Float64_array_output[2]", "b.Float64_array_input[1]")
        .unwrap();
    Arc::new(s.build().unwrap())
}

#[test]
fn every_type_crosses_a_connection_of_its_own_type_and_reads_back_by_handle() {
    let system = pair();
    let mut x = Execution::new(Arc::clone(&system), H).unwrap();
    let f32_out = system.var::<f32>("b.Float32_output").unwrap();
    let i8_out = system.var::<i8>("b.Int8_output").unwrap();
    let u8_out = system.var::<u8>("b.UInt8_output").unwrap();
    let i16_out = system.var::<i16>("b.Int16_output").unwrap();
    let u16_out = system.var::<u16>("b.UInt16_output").unwrap();
    let u32_out = system.var::<u32>("b.UInt32_output").unwrap();
    let i64_out = system.var::<i64>("b.Int64_output").unwrap();
    let u64_out = system.var::<u64>("b.UInt64_output").unwrap();
    let bool_out = system.var::<bool>("b.Boolean_output").unwrap();
    let string_out = system.var::<String>("b.String_output").unwrap();
    let binary_out = system.var::<Vec<u8>>("b.Binary_output").unwrap();
    let enum_out = system.var::<i64>("b.Enumeration_output").unwrap();
    let array_out = system.var::<f64>("b.Float64_array_output[1]").unwrap();
    let array_kept = system.var::<f64>("b.Float64_array_output[2]").unwrap();
    x.initialize().unwrap();
    for _ in 0..7 {
        x.step().unwrap();
    }
    // k = 7 steps: b's input is a's output at the same point (propagating), b moves it by k
    assert_eq!(x.get(&f32_out).unwrap(), 0.5 + 14.0);
    assert_eq!(x.get(&i8_out).unwrap(), -86);
    assert_eq!(x.get(&u8_out).unwrap(), 214);
    assert_eq!(x.get(&i16_out).unwrap(), -29986);
    assert_eq!(x.get(&u16_out).unwrap(), 60014);
    assert_eq!(x.get(&u32_out).unwrap(), 4_000_000_014);
    assert_eq!(x.get(&i64_out).unwrap(), -8_999_999_999_999_999_986);
    // 2^64 - 6 + 14 wraps to 8
    assert_eq!(x.get(&u64_out).unwrap(), 8);
    // false flipped 7 times by a, 7 more by b
    assert!(!x.get(&bool_out).unwrap());
    assert_eq!(x.get(&string_out).unwrap(), "p:p:hello#7#7");
    assert_eq!(x.get(&binary_out).unwrap(), b"foo\x07\x07");
    // item 1 moved 7 items on (to 2), then 7 more (to 3)
    assert_eq!(x.get(&enum_out).unwrap(), 3);
    // b.Float64_array_input[1] = a.Float64_array_output[2] = 2 * 2 + 7; element 2 kept its 2
    assert_eq!(x.get(&array_out).unwrap(), 2.0 * 11.0 + 7.0);
    assert_eq!(x.get(&array_kept).unwrap(), 2.0 * 2.0 + 7.0);
    assert_eq!(x.value("b.UInt64_output").unwrap(), 8.0);
    assert_eq!(
        x.value_of("a.Binary_output").unwrap(),
        Value::Binary(b"foo\x07".to_vec())
    );
    assert!(
        x.value("a.String_output")
            .unwrap_err()
            .to_string()
            .contains("is a String; value reads numbers")
    );
    x.terminate().unwrap();
}

#[test]
fn connections_join_equal_types_only_and_handles_their_own_type() {
    let mut s = SystemBuilder::new("types-mismatch");
    s.add_fmu("a", &types()).unwrap();
    s.add_fmu("b", &types()).unwrap();
    for (from, to) in [
        ("a.Int8_output", "b.Int16_input"),
        ("a.Float32_output", "b.Float64_input"),
        ("a.UInt64_output", "b.Int64_input"),
        ("a.String_output", "b.Binary_input"),
    ] {
        let e = s.connect(from, to).err().unwrap().to_string();
        assert!(e.contains(from) && e.contains(to), "{from} -> {to}: {e}");
    }
    let system = s.build().unwrap();
    let e = system.var::<i32>("a.Int8_output").unwrap_err().to_string();
    assert!(
        e.contains("is a Int8 variable; the handle asked for a Integer"),
        "{e}"
    );
    assert_eq!(
        system.variable("a.Enumeration_output").unwrap().1.ty,
        VarType::Int64,
        "an FMI 3.0 Enumeration is an Int64"
    );
    // the structural parameter sizes the array: not settable (no Configuration Mode)
    let mut system = system;
    let e = system.set_parameter_text("a.n=4", "--set").unwrap_err();
    assert!(e.to_string().contains("structuralParameter"), "{e}");
}

#[test]
fn every_type_is_set_from_text_and_a_value_out_of_its_range_is_refused_by_name() {
    let mut system = System::from_fmu(&types(), "t").unwrap();
    for item in [
        "t.Float32_input=-0.75",
        "t.Int8_input=127",
        "t.UInt8_input=0",
        "t.Int16_input=32767",
        "t.UInt16_input=1",
        "t.UInt32_input=7",
        "t.Int64_input=9223372036854775807",
        "t.UInt64_input=18446744073709551615",
        "t.Boolean_input=true",
        "t.String_input=a, \"quoted\" text",
        "t.Binary_input=00ff",
        "t.Enumeration_input=3",
        "t.String_parameter=q",
        "t.Float64_array_input[3]=-1.5",
    ] {
        system
            .set_parameter_text(item, "--set")
            .unwrap_or_else(|e| panic!("{item}: {e}"));
    }
    for (item, says) in [
        ("t.Int8_input=128", "is not a Int8 value"),
        ("t.UInt64_input=-1", "is not a UInt64 value"),
        ("t.Binary_input=0f0", "is not a Binary value"),
    ] {
        let e = system.set_parameter_text(item, "--set").unwrap_err();
        assert!(e.to_string().contains(says), "{item}: {e}");
    }
    let system = Arc::new(system);
    let mut x = Execution::new(Arc::clone(&system), H).unwrap();
    x.initialize().unwrap();
    x.step().unwrap();
    let v = |x: &mut Execution, n: &str| x.value_of(&format!("t.{n}")).unwrap();
    assert_eq!(v(&mut x, "Float32_output"), Value::Float32(0.25));
    assert_eq!(v(&mut x, "Int8_output"), Value::Int8(-128), "127 + 1 wraps");
    assert_eq!(v(&mut x, "UInt8_output"), Value::UInt8(1));
    assert_eq!(v(&mut x, "Int16_output"), Value::Int16(-32768));
    assert_eq!(v(&mut x, "UInt32_output"), Value::UInt32(8));
    assert_eq!(v(&mut x, "Int64_output"), Value::Int64(i64::MIN));
    assert_eq!(v(&mut x, "UInt64_output"), Value::UInt64(0));
    assert_eq!(v(&mut x, "Boolean_output"), Value::Boolean(false));
    assert_eq!(
        v(&mut x, "String_output"),
        Value::String("q:a, \"quoted\" text#1".into())
    );
    assert_eq!(v(&mut x, "Binary_output"), Value::Binary(vec![0, 0xff, 1]));
    assert_eq!(v(&mut x, "Enumeration_output"), Value::Int64(1));
    assert_eq!(v(&mut x, "Float64_array_output[3]"), Value::Real(-2.0));
    assert_eq!(v(&mut x, "Float64_array_output[1]"), Value::Real(3.0));
    assert_eq!(
        v(&mut x, "resource_text"),
        Value::String("Hello from the resources folder".into())
    );
}

fn record(out: &std::path::Path) {
    let system = Arc::new(System::from_fmu(&types(), "t").unwrap());
    let recorder = Recorder::new(&system, &Output::File(out.to_path_buf()), None).unwrap();
    let mut x = Execution::new(system, H).unwrap();
    x.add_observer(recorder);
    x.simulate_until(0.2, 10).unwrap();
    x.terminate().unwrap();
}

#[test]
fn csv_holds_each_type_in_its_own_text() {
    let d = test_support::scratch_dir("types-csv", "run");
    let out = d.join("t.csv");
    record(&out);
    let text = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 4, "a header and 3 rows: {text}");
    assert_eq!(
        lines[0],
        "time,t.Float32_output,t.Float64_output,t.Int8_output,t.UInt8_output,t.Int16_output,\
         t.UInt16_output,t.Int32_output,t.UInt32_output,t.Int64_output,t.UInt64_output,\
         t.Boolean_output,t.String_output,t.Binary_output,t.Enumeration_output,\
         t.Float64_array_output[1],t.Float64_array_output[2],t.Float64_array_output[3],\
         \"t.Int32_matrix_output[1,1]\",\"t.Int32_matrix_output[1,2]\",\
         \"t.Int32_matrix_output[1,3]\",\"t.Int32_matrix_output[2,1]\",\
         \"t.Int32_matrix_output[2,2]\",\"t.Int32_matrix_output[2,3]\",t.resource_text"
    );
    // k = 1: a Float32 as its own shortest text, integers exact at the ends of their ranges,
    // the matrix in row-major order
    assert_eq!(
        lines[2],
        "0.1,1.5,1.25,-99,201,-29999,60001,-1999999999,4000000001,-8999999999999999999,\
         18446744073709551611,1,p:hello#1,666f6f01,2,3.0,5.0,7.0,12,13,14,22,23,24,\
         Hello from the resources folder"
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn parquet_keeps_each_type() {
    use parquet::basic::{LogicalType, Type as Physical};
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::Field;
    let d = test_support::scratch_dir("types-parquet", "run");
    let out = d.join("t.parquet");
    record(&out);
    let reader = SerializedFileReader::new(std::fs::File::open(&out).unwrap()).unwrap();
    let schema = reader.metadata().file_metadata().schema_descr_ptr();
    let column = |name: &str| {
        let c = schema
            .columns()
            .iter()
            .find(|c| c.name() == name)
            .unwrap_or_else(|| panic!("no column {name}"));
        (c.physical_type(), c.logical_type_ref().cloned())
    };
    let int = |w, s| Some(LogicalType::integer(w, s));
    for (name, want) in [
        ("t.Float32_output", (Physical::FLOAT, None)),
        ("t.Float64_output", (Physical::DOUBLE, None)),
        ("t.Int8_output", (Physical::INT32, int(8, true))),
        ("t.UInt8_output", (Physical::INT32, int(8, false))),
        ("t.Int16_output", (Physical::INT32, int(16, true))),
        ("t.UInt16_output", (Physical::INT32, int(16, false))),
        ("t.Int32_output", (Physical::INT32, None)),
        ("t.UInt32_output", (Physical::INT32, int(32, false))),
        ("t.Int64_output", (Physical::INT64, int(64, true))),
        ("t.UInt64_output", (Physical::INT64, int(64, false))),
        ("t.Enumeration_output", (Physical::INT64, int(64, true))),
        ("t.Boolean_output", (Physical::BOOLEAN, None)),
        (
            "t.String_output",
            (Physical::BYTE_ARRAY, Some(LogicalType::String)),
        ),
        ("t.Binary_output", (Physical::BYTE_ARRAY, None)),
        ("t.Int32_matrix_output[2,3]", (Physical::INT32, None)),
    ] {
        assert_eq!(column(name), want, "{name}");
    }
    let rows: Vec<_> = reader
        .get_row_iter(None)
        .unwrap()
        .map(|r| r.unwrap())
        .collect();
    assert_eq!(rows.len(), 3);
    let field = |row: usize, name: &str| {
        rows[row]
            .get_column_iter()
            .find(|(n, _)| n.as_str() == name)
            .map(|(_, f)| f.clone())
            .unwrap()
    };
    // read back through the logical types: the unsigned ones as unsigned values
    assert_eq!(
        field(0, "t.UInt64_output"),
        Field::ULong(18_446_744_073_709_551_610)
    );
    assert_eq!(field(0, "t.UInt32_output"), Field::UInt(4_000_000_000));
    assert_eq!(field(1, "t.Int8_output"), Field::Byte(-99));
    assert_eq!(field(1, "t.Float32_output"), Field::Float(1.5));
    assert_eq!(field(2, "t.String_output"), Field::Str("p:hello#2".into()));
    assert_eq!(
        field(2, "t.Binary_output"),
        Field::Bytes(parquet::data_type::ByteArray::from(b"foo\x02".to_vec()))
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn strings_and_binaries_stay_out_of_memory_columns_of_numbers() {
    let system = System::from_fmu(&types(), "t").unwrap();
    let e = Recorder::new(
        &system,
        &Output::Memory,
        Some(&["t.String_output".to_string()]),
    )
    .err()
    .unwrap()
    .to_string();
    assert!(e.contains("a String is not recorded in memory"), "{e}");
    let system = Arc::new(system);
    let recorder = Recorder::new(&system, &Output::Memory, None).unwrap();
    let mut x = Execution::new(system, H).unwrap();
    let id = x.add_observer(recorder);
    x.simulate_until(0.1, 10).unwrap();
    let table = x
        .remove_observer::<Recorder>(id)
        .and_then(Recorder::into_table)
        .unwrap();
    assert!(
        !table
            .header
            .iter()
            .any(|h| h.contains("String") || h.contains("Binary"))
    );
    assert_eq!(
        table.column("t.UInt64_output").unwrap(),
        &[18_446_744_073_709_551_610.0, 18_446_744_073_709_551_611.0]
    );
    assert_eq!(
        table.column("t.Int32_matrix_output[1,2]").unwrap(),
        &[12.0, 13.0]
    );
}

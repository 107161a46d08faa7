//! Where a run's rows go (cosim/src/recording.rs): a Parquet recording holds the same values
//! as the CSV one, bit for bit, with the declared column types, in bounded row groups, and a
//! run that fails still leaves a complete file; an in-memory run equals the file runs; an
//! execution run again resets its instances instead of making new ones and gives the same
//! results as fresh instances.

mod common;
use cosim_engine::{
    Execution, Output, ROW_GROUP_ROWS, RunOptions, System, Table, run, run_on, ssp,
};
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::record::Field;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use test_support::packed_ssp as ssp_path;

fn scratch(name: &str) -> PathBuf {
    test_support::scratch_dir("flexarm-recording", name)
}

fn options(stop: f64) -> RunOptions {
    RunOptions {
        stop,
        ..RunOptions::default()
    }
}

/// The recorded variables of `RunOptions` from their names.
fn names(list: &[&str]) -> Option<Vec<String>> {
    Some(list.iter().map(|n| n.to_string()).collect())
}

/// A CSV recording as columns (header, values).
fn read_csv(path: &Path) -> Table {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(str::to_string).collect();
    let mut columns = vec![Vec::new(); header.len()];
    for rec in r.records() {
        for (c, x) in columns.iter_mut().zip(rec.unwrap().iter()) {
            c.push(x.parse::<f64>().unwrap());
        }
    }
    Table { header, columns }
}

/// A Parquet recording as columns, with each column's value kind and the row groups' sizes,
/// read by the parquet crate's own reader.
fn read_parquet(path: &Path) -> (Table, Vec<&'static str>, Vec<i64>) {
    let reader = SerializedFileReader::new(std::fs::File::open(path).unwrap()).unwrap();
    let groups = (0..reader.num_row_groups())
        .map(|i| reader.metadata().row_group(i).num_rows())
        .collect();
    let mut header = Vec::new();
    let mut kinds = Vec::new();
    let mut columns: Vec<Vec<f64>> = Vec::new();
    for (r, row) in reader.get_row_iter(None).unwrap().enumerate() {
        let row = row.unwrap();
        for (c, (name, field)) in row.get_column_iter().enumerate() {
            let (kind, x) = match field {
                Field::Double(x) => ("double", *x),
                Field::Int(x) => ("int32", *x as f64),
                Field::Bool(x) => ("bool", f64::from(u8::from(*x))),
                other => panic!("{name}: unexpected field {other:?}"),
            };
            if r == 0 {
                header.push(name.clone());
                kinds.push(kind);
                columns.push(Vec::new());
            }
            columns[c].push(x);
        }
    }
    (Table { header, columns }, kinds, groups)
}

fn assert_same_bits(a: &Table, b: &Table, what: &str) {
    assert_eq!(a.header, b.header, "{what}: headers");
    for (name, (x, y)) in a.header.iter().zip(a.columns.iter().zip(&b.columns)) {
        assert_eq!(x.len(), y.len(), "{what}: {name} rows");
        for (k, (p, q)) in x.iter().zip(y).enumerate() {
            assert_eq!(
                p.to_bits(),
                q.to_bits(),
                "{what}: {name} row {k}: {p} vs {q}"
            );
        }
    }
}

#[test]
fn a_parquet_recording_holds_the_csv_values_bit_for_bit_with_the_declared_types() {
    let d = scratch("types");
    let system = Arc::new(System::resolve(ssp::open(&ssp_path("ifntsmc2")).unwrap()).unwrap());
    run(Arc::clone(&system), &options(0.5), &d.join("run.csv")).unwrap();
    run(Arc::clone(&system), &options(0.5), &d.join("run.parquet")).unwrap();
    let csv = read_csv(&d.join("run.csv"));
    let (pq, kinds, groups) = read_parquet(&d.join("run.parquet"));
    assert_same_bits(&csv, &pq, "CSV against Parquet");
    assert_eq!(csv.columns[0].len(), 251);
    assert_eq!(groups, vec![251]);
    // the column types follow the variables' types in the model descriptions
    let kind = |name: &str| kinds[pq.header.iter().position(|h| h == name).unwrap()];
    assert_eq!(kind("time"), "double");
    assert_eq!(kind("plant.theta2"), "double");
    assert_eq!(kind("plant.validity_warning"), "bool");
    for (name, k) in pq.header.iter().zip(&kinds) {
        let declared = system
            .components
            .iter()
            .find_map(|c| {
                let var = name.strip_prefix(&format!("{}.", c.name))?;
                c.description().variable(var)
            })
            .map(|v| format!("{:?}", v.ty));
        if let Some(ty) = declared {
            let expected = match ty.as_str() {
                "Real" => "double",
                "Integer" => "int32",
                "Boolean" => "bool",
                other => panic!("{name}: {other}"),
            };
            assert_eq!(*k, expected, "{name}");
        }
    }
    // the log is written beside the Parquet file as beside a CSV
    assert!(d.join("run.log").exists());
    let _ = std::fs::remove_dir_all(&d);
}

/// The plant's latched validity flags are recorded as the FMU reports them (Booleans are
/// read one by one, not in the batched Real reads): false at rest at t = 0; the deflection
/// flag raised by the first communication point where the recorded |w_tip| reaches
/// deflection_limit * L2 (it may rise earlier, at a sub-step in between) and held from then
/// on; validity_warning = softening_exceeded or deflection_exceeded in every row. The paper's
/// case leaves the small-deflection domain (docs/truth-model.md; at 38 ms), so both values
/// occur.
/// CSV, Parquet and memory hold the same 0/1.
#[test]
fn boolean_outputs_are_recorded_as_the_fmu_reports_them() {
    let d = scratch("booleans");
    let system = Arc::new(System::resolve(ssp::open(&ssp_path("ifntsmc2")).unwrap()).unwrap());
    let mut opts = options(0.5);
    opts.variables = names(&[
        "plant.validity_warning",
        "plant.softening_exceeded",
        "plant.deflection_exceeded",
        "plant.w_tip",
        "plant.L2",
        "plant.deflection_limit",
    ]);
    run(Arc::clone(&system), &opts, &d.join("flags.csv")).unwrap();
    run(Arc::clone(&system), &opts, &d.join("flags.parquet")).unwrap();
    let mut exec = Execution::new(Arc::clone(&system), opts.step).unwrap();
    let (_, table) = run_on(&mut exec, &opts, &Output::Memory).unwrap();
    let table = table.unwrap();
    let csv = read_csv(&d.join("flags.csv"));
    assert_same_bits(&csv, &table, "CSV against memory");
    assert_same_bits(
        &csv,
        &read_parquet(&d.join("flags.parquet")).0,
        "CSV against Parquet",
    );
    let col = |n: &str| csv.column(n).unwrap().to_vec();
    let (warning, soft, defl) = (
        col("plant.validity_warning"),
        col("plant.softening_exceeded"),
        col("plant.deflection_exceeded"),
    );
    let bound = col("plant.deflection_limit")[0] * col("plant.L2")[0];
    let w = col("plant.w_tip");
    assert_eq!(
        (warning[0], soft[0], defl[0]),
        (0.0, 0.0, 0.0),
        "at rest at t = 0"
    );
    let first_out = w
        .iter()
        .position(|x| x.abs() >= bound)
        .expect("the paper's case leaves the small-deflection domain");
    assert_eq!(
        defl[first_out], 1.0,
        "row {first_out}: |w_tip| {} >= {bound}",
        w[first_out]
    );
    for k in 0..w.len() {
        for x in [warning[k], soft[k], defl[k]] {
            assert!(x == 0.0 || x == 1.0, "row {k}: {x}");
        }
        assert_eq!(warning[k], soft[k].max(defl[k]), "row {k}");
        if k > 0 {
            assert!(defl[k] >= defl[k - 1], "row {k}: the flag is latched");
        }
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// Integer variables (here the plant's and the controller's Integer parameters, which hold
/// their values for the whole run) are INT32 columns, each with its own value, between Real
/// columns; the file is Snappy-compressed and names its writer; the report counts the rows.
#[test]
fn integer_columns_hold_their_own_values_and_the_file_names_its_writer() {
    use parquet::basic::Compression;
    let d = scratch("integers");
    let system = Arc::new(System::resolve(ssp::open(&ssp_path("ifntsmc2")).unwrap()).unwrap());
    let mut opts = options(0.1);
    opts.variables = names(&[
        "plant.n_modes",
        "plant.theta2",
        "plant.max_substeps",
        "controller.method",
        "controller.switching",
    ]);
    let path = d.join("ints.parquet");
    let report = run(Arc::clone(&system), &opts, &path).unwrap();
    assert_eq!(
        (report.steps, report.rows),
        (50, 51),
        "0.1 s: 50 steps, 51 rows"
    );
    run(Arc::clone(&system), &opts, &d.join("ints.csv")).unwrap();
    let (pq, kinds, _) = read_parquet(&path);
    assert_same_bits(&read_csv(&d.join("ints.csv")), &pq, "CSV against Parquet");
    assert_eq!(
        kinds,
        ["double", "int32", "double", "int32", "int32", "int32"]
    );
    for (name, value) in [
        ("plant.n_modes", 2.0),
        ("plant.max_substeps", 100_000.0),
        ("controller.method", 4.0),
        ("controller.switching", 1.0),
    ] {
        let col = pq.column(name).unwrap();
        assert_eq!(col.len(), 51);
        assert!(col.iter().all(|&x| x == value), "{name}: {:?}", &col[..3]);
    }
    let reader = SerializedFileReader::new(std::fs::File::open(&path).unwrap()).unwrap();
    let meta = reader.metadata();
    assert_eq!(
        meta.file_metadata().created_by(),
        Some(format!("cosim-engine {}", env!("CARGO_PKG_VERSION")).as_str())
    );
    for c in meta.row_group(0).columns() {
        assert_eq!(c.compression(), Compression::SNAPPY, "{}", c.column_path());
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_long_parquet_recording_is_written_in_bounded_row_groups() {
    let d = scratch("groups");
    let system = Arc::new(System::resolve(ssp::open(&ssp_path("smc2")).unwrap()).unwrap());
    let mut opts = options(40.0);
    opts.variables = Some(vec!["plant.theta2".into(), "controller.u2".into()]);
    run(Arc::clone(&system), &opts, &d.join("long.parquet")).unwrap();
    run(Arc::clone(&system), &opts, &d.join("long.csv")).unwrap();
    let (pq, _, groups) = read_parquet(&d.join("long.parquet"));
    assert_eq!(
        groups,
        vec![ROW_GROUP_ROWS as i64, 20_001 - ROW_GROUP_ROWS as i64]
    );
    assert_same_bits(&read_csv(&d.join("long.csv")), &pq, "40 s run");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn an_in_memory_run_equals_the_file_run_and_a_reset_execution_runs_like_a_new_one() {
    let d = scratch("pool");
    let mut system = Arc::new(System::resolve(ssp::open(&ssp_path("ifntsmc2")).unwrap()).unwrap());
    run(Arc::clone(&system), &options(1.0), &d.join("fresh.csv")).unwrap();
    let fresh = read_csv(&d.join("fresh.csv"));
    // the run's execution is gone: the system is this test's alone again
    Arc::get_mut(&mut system)
        .unwrap()
        .set_parameter_text("controller.c1=2.5", "--set")
        .unwrap();
    run(Arc::clone(&system), &options(1.0), &d.join("other.csv")).unwrap();
    let other_file = read_csv(&d.join("other.csv"));
    Arc::get_mut(&mut system)
        .unwrap()
        .set_parameter_text("controller.c1=2.0", "--set")
        .unwrap();

    let mut exec = Execution::new(Arc::clone(&system), 0.002).unwrap();
    let (_, first) = run_on(&mut exec, &options(1.0), &Output::Memory).unwrap();
    // a second run on the reset instances with another parameter value, then a third with
    // the system's own: each equals a run on new instances
    exec.reset().unwrap();
    exec.set_parameter_text("controller.c1=2.5", "--set")
        .unwrap();
    let (_, other) = run_on(&mut exec, &options(1.0), &Output::Memory).unwrap();
    assert_same_bits(&other_file, &other.unwrap(), "c1 = 2.5");
    // run_on resets an execution that ran, and the reset restores the system's parameters
    let (_, again) = run_on(&mut exec, &options(1.0), &Output::Memory).unwrap();
    assert_same_bits(&fresh, &first.unwrap(), "first in-memory run");
    assert_same_bits(&fresh, &again.unwrap(), "after a reset");
    // a run that fails names the parameter; the execution then starts afresh on new
    // instances and runs like a new one
    exec.reset().unwrap();
    exec.set_parameter_text("plant.EI=-1", "--set").unwrap();
    let e = run_on(&mut exec, &options(1.0), &Output::Memory).unwrap_err();
    assert!(format!("{e:#}").contains("EI"), "{e:#}");
    let e = exec.step().unwrap_err();
    assert!(
        matches!(e, cosim_engine::Error::State(_)),
        "a failed execution does not step: {e}"
    );
    let (_, after) = run_on(&mut exec, &options(1.0), &Output::Memory).unwrap();
    assert_same_bits(&fresh, &after.unwrap(), "after a failure");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_parquet_run_that_fails_mid_way_keeps_the_rows_so_far_in_a_complete_file() {
    let d = scratch("midrun");
    std::fs::create_dir_all(d.join("resources")).unwrap();
    common::write_midrun_system(&d);
    let system = Arc::new(System::resolve(ssp::open(&d).unwrap()).unwrap());
    let e = run(Arc::clone(&system), &options(5.0), &d.join("out.parquet")).unwrap_err();
    assert!(format!("{e:#}").contains("results up to"), "{e:#}");
    let (pq, _, groups) = read_parquet(&d.join("out.parquet"));
    let rows = pq.columns[0].len();
    assert!(rows > 10 && rows < 2501, "{rows} rows");
    assert_eq!(groups.iter().sum::<i64>(), rows as i64);
    assert!(pq.columns.iter().flatten().all(|x| x.is_finite()));
    let _ = std::fs::remove_dir_all(&d);
}

/// A run that fails before its first row (a recorded variable that does not exist) still
/// writes its FMU log, creating the output's folder for it; the error is the master's own
/// message alone when the FMUs said nothing, with no empty "FMU messages" context added.
#[test]
fn a_run_that_fails_before_recording_still_writes_its_log_and_a_bare_error() {
    let d = scratch("early");
    let system = Arc::new(System::resolve(ssp::open(&ssp_path("ifntsmc2")).unwrap()).unwrap());
    let mut opts = options(0.1);
    opts.variables = Some(vec!["nosuch.theta2".into()]);
    let out = d.join("not/yet/made/run.csv");
    let e = run(Arc::clone(&system), &opts, &out).unwrap_err();
    assert_eq!(
        format!("{e:#}"),
        "variable nosuch.theta2: no component nosuch"
    );
    assert!(
        d.join("not/yet/made/run.log").exists(),
        "the log is written beside the output, its folder created"
    );
    assert!(
        !out.exists(),
        "no results file for a run that never recorded"
    );
    let _ = std::fs::remove_dir_all(&d);
}

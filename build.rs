//! The models' interface as plain data: every `modelDescription/*.xml` is parsed and checked
//! (fmi2-codegen), so the models crate does not build when a description is inconsistent,
//! and the declared start values of each are emitted as `(name, f64)` pairs with no FMI types
//! (`flexarm::declared::<model>::start("L1")`). The model code keeps its own defaults (set A,
//! the tuned gains); the tests compare both, so the interface and the code cannot drift.

use std::path::Path;

fn main() {
    let dir = Path::new("modelDescription");
    println!("cargo::rerun-if-changed=modelDescription");
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .expect("modelDescription/ must exist")
        .map(|e| e.expect("readable directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "xml"))
        .collect();
    entries.sort();
    let out_dir = std::env::var("OUT_DIR").expect("OUT_DIR is set by cargo");
    let mut index = String::new();
    for path in entries {
        println!("cargo::rerun-if-changed={}", path.display());
        let fail = |e: String| -> ! { panic!("{}: {e}", path.display()) };
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| fail(e.to_string()));
        let md = fmi2_codegen::parse(&text).unwrap_or_else(|e| fail(e));
        fmi2_codegen::check(&md, &fmi2_codegen::Policy::default()).unwrap_or_else(|e| fail(e));
        let code = fmi2_codegen::emit_start_values(&md).unwrap_or_else(|e| fail(e));
        let module = fmi2_codegen::snake(&md.model_name);
        let file = format!("declared_{module}.rs");
        std::fs::write(Path::new(&out_dir).join(&file), code).expect("writable OUT_DIR");
        index.push_str(&format!(
            "/// Start values declared by modelDescription/{}.\npub mod {module} {{\n    include!(concat!(env!(\"OUT_DIR\"), \"/{file}\"));\n}}\n",
            path.file_name().unwrap().to_string_lossy()
        ));
    }
    std::fs::write(Path::new(&out_dir).join("declared.rs"), index).expect("writable OUT_DIR");
}

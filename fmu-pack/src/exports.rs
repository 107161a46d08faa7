//! What an importer checks before it binds an FMU's binary: that the shared library exports
//! every FMI 2.0 entry point (`fmi_slave::ENTRY_POINTS`), or every FMI 3.0 one
//! (`fmi_slave::fmi3::ENTRY_POINTS`), checked by the packer on the libraries it builds, so
//! that a missing function is a named error and not a failure at an importer's first call.
//!
//! The exports are read from the file's symbol table (ELF, Mach-O or PE, by the `object`
//! crate), not by loading it: the library is loaded once, by whoever runs it, and a check
//! runs none of its code.

use object::{Object, ObjectSymbol};
use std::path::Path;

/// The largest binary read (a shared library is a few MB; the bound keeps a hostile archive
/// member from being read whole).
pub const MAX_BINARY_BYTES: u64 = 512 << 20;

/// The FMI 2.0 entry points (`ENTRY_POINTS`) that the shared library at `lib` does not export
/// (empty when it exports them all), or why its symbol table cannot be read.
pub fn missing_entry_points(lib: &Path) -> Result<Vec<&'static str>, String> {
    missing_of(lib, fmi_slave::ENTRY_POINTS)
}

/// The FMI 3.0 entry points (`fmi3::ENTRY_POINTS`) that the library at `lib` does not export.
pub fn missing_fmi3_entry_points(lib: &Path) -> Result<Vec<&'static str>, String> {
    missing_of(lib, fmi_slave::fmi3::ENTRY_POINTS)
}

/// The FMI 2.0 Model Exchange entry points (`MODEL_EXCHANGE_ENTRY_POINTS`) that the library at
/// `lib` does not export.
pub fn missing_model_exchange_entry_points(lib: &Path) -> Result<Vec<&'static str>, String> {
    missing_of(lib, fmi_slave::MODEL_EXCHANGE_ENTRY_POINTS)
}

/// The names of `wanted` that the library at `lib` does not export.
fn missing_of(lib: &Path, wanted: &[&'static str]) -> Result<Vec<&'static str>, String> {
    let shown = lib.display();
    let len = std::fs::metadata(lib)
        .map_err(|e| format!("cannot read {shown}: {e}"))?
        .len();
    if len > MAX_BINARY_BYTES {
        return Err(format!(
            "{shown}: {len} bytes, more than the {MAX_BINARY_BYTES} a binary may have"
        ));
    }
    let bytes = std::fs::read(lib).map_err(|e| format!("cannot read {shown}: {e}"))?;
    let file = object::File::parse(&*bytes)
        .map_err(|e| format!("{shown} is not a shared library this platform knows: {e}"))?;
    let mut exported: Vec<Vec<u8>> = file
        .exports()
        .map_err(|e| format!("{shown}: cannot read its exports: {e}"))?
        .iter()
        .map(|e| e.name().to_vec())
        .collect();
    // an ELF library's exports() lists only what its export table offers; its dynamic symbols
    // that are defined and global are what the dynamic linker binds
    exported.extend(
        file.dynamic_symbols()
            .filter(|s| s.is_definition() && s.is_global())
            .filter_map(|s| s.name_bytes().ok().map(<[u8]>::to_vec)),
    );
    // Mach-O names carry the C compiler's leading underscore
    let is_exported = |name: &str| {
        exported.iter().any(|e| {
            e.as_slice() == name.as_bytes()
                || (e.first() == Some(&b'_') && &e[1..] == name.as_bytes())
        })
    };
    Ok(wanted.iter().copied().filter(|s| !is_exported(s)).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_that_is_no_library_or_too_large_is_named_without_being_read_whole() {
        let dir = std::env::temp_dir().join(format!("fmi2-exports-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let text = dir.join("text.so");
        std::fs::write(&text, "not a library").unwrap();
        let e = missing_entry_points(&text).unwrap_err();
        assert!(e.contains("text.so is not a shared library"), "{e}");
        // a sparse file one byte over the bound: refused by its size
        let big = dir.join("big.so");
        std::fs::File::create(&big)
            .unwrap()
            .set_len(MAX_BINARY_BYTES + 1)
            .unwrap();
        let e = missing_entry_points(&big).unwrap_err();
        assert!(e.contains("more than the"), "{e}");
        let e = missing_entry_points(&dir.join("absent.so")).unwrap_err();
        assert!(e.contains("cannot read") && e.contains("absent.so"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

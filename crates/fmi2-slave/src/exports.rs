//! What an importer checks before it binds an FMU's binary: that the shared library exports
//! every FMI 2.0 entry point (`ENTRY_POINTS`). Used by the packer on the libraries it builds
//! and by the co-simulation engine on every FMU it loads, so that a missing function is a
//! named error and not a failure at its first call.

use std::path::Path;

/// The entry points of `ENTRY_POINTS` that the shared library at `lib` does not export (empty
/// when it exports them all), or why the library cannot be loaded.
pub fn missing_entry_points(lib: &Path) -> Result<Vec<&'static str>, String> {
    // SAFETY: loading an FMU's binary runs its initialisers, as every importer does (the fmi
    // crate loads the same library to call it); nothing else of it is run here.
    let library = unsafe { libloading::Library::new(lib) }
        .map_err(|e| format!("cannot load {}: {e}", lib.display()))?;
    Ok(crate::ENTRY_POINTS
        .iter()
        .copied()
        // SAFETY: only the symbol's address is looked up, as a pointer-sized value that is
        // never dereferenced or called.
        .filter(|s| unsafe { library.get::<*const ()>(s.as_bytes()) }.is_err())
        .collect())
}

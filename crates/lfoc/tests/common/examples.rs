//! The bundled example programs, for the tests that compile every one of them.

#![allow(dead_code)]

use std::path::PathBuf;

/// `examples/*.lfo`, sorted by name.
pub fn paths() -> Vec<PathBuf> {
    lfo_files(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples"))
}

/// The `.lfo` files of directory `dir`, sorted by name.
pub fn lfo_files(dir: &str) -> Vec<PathBuf> {
    let dir = PathBuf::from(dir);
    #[allow(clippy::disallowed_methods)] // tests read their programs directly
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|entry| entry.expect("directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "lfo"))
        .collect();
    files.sort();
    files
}

/// `examples/*.lfo`, sorted by name, as (file stem, text).
pub fn texts() -> Vec<(String, String)> {
    paths()
        .iter()
        .map(|f| {
            let stem = f
                .file_stem()
                .expect("file name")
                .to_string_lossy()
                .into_owned();
            #[allow(clippy::disallowed_methods)]
            let text = std::fs::read_to_string(f).expect("example readable");
            (stem, text)
        })
        .collect()
}

/// The text of `examples/NAME` (NAME with its `.lfo`).
pub fn text(name: &str) -> String {
    let path = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples")).join(name);
    #[allow(clippy::disallowed_methods)]
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text
}

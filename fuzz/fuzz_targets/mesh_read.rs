//! The mesh readers' boundary: any bytes under any of the three extensions either become a
//! mesh and convex pieces or a `MeshProblem`, never a panic.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use lfoc::robot::mesh::{self, HullParams};

fuzz_target!(|data: &[u8]| {
    let Some((&selector, bytes)) = data.split_first() else {
        return;
    };
    let name = ["m.stl", "m.dae", "m.obj"][usize::from(selector % 3)];
    if let Ok(m) = mesh::read(bytes, Path::new(name)) {
        if m.triangles.len() <= 2_000 {
            let _ = mesh::approximate(&m, [1.0; 3], &HullParams::default());
        }
    }
});

//! Fuzz the STL reader and the validation of whatever it reads: neither may panic on any input.
#![no_main]

use janus_mesh::{fix_orientation, read_stl_bytes, validate, StlReadOptions, ValidateOptions};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(mesh) = read_stl_bytes(data, &StlReadOptions::default()) {
        let _ = validate(&mesh, &ValidateOptions::default());
        let _ = fix_orientation(&mesh);
        let _ = mesh.quality();
        let _ = mesh.euler_characteristic();
    }
});

//! A program compiled on a loaded target, for the tests that read what it lowers to.

#![allow(dead_code)]

use lfoc::lower::pipeline::{compile_with, Options, Output};
use lfoc::retarget::Retargeter;

/// `source` compiled with the default options; a failure panics with the target's name and
/// every diagnostic's message.
pub fn compile(retargeter: &mut Retargeter, source: &str) -> Output {
    compile_with(source, retargeter, &Options::default()).unwrap_or_else(|d| {
        panic!(
            "{}: {:?}",
            retargeter.target().name,
            d.iter().map(|d| &d.message).collect::<Vec<_>>()
        )
    })
}

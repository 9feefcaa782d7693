//! Any text: parsing never panics, every diagnostic span lies on character boundaries inside
//! the text, rendering never panics, and a clean program formats idempotently.
#![no_main]

use libfuzzer_sys::fuzz_target;
use lfoc::library::Library;
use lfoc::syntax;

fuzz_target!(|data: &[u8]| {
    let Ok(source) = std::str::from_utf8(data) else {
        return;
    };
    thread_local! {
        static LIBRARY: Library = Library::standard();
    }
    LIBRARY.with(|library| {
        let (program, diagnostics) = syntax::parse(source, library);
        for d in &diagnostics {
            for label in &d.labels {
                assert!(label.span.start <= label.span.end && label.span.end <= source.len());
                assert!(source.is_char_boundary(label.span.start));
                assert!(source.is_char_boundary(label.span.end));
            }
        }
        if diagnostics.is_empty() {
            let once = syntax::format(&program, library);
            let (again, d2) = syntax::parse(&once, library);
            assert!(d2.is_empty(), "fmt output does not parse:\n{once}");
            assert_eq!(syntax::format(&again, library), once);
        } else {
            let path = std::path::Path::new("fuzz.lfo");
            let _ = lfoc::cli::render::human(path, source, &diagnostics);
            let _ = lfoc::cli::render::json(path, source, &diagnostics);
        }
    });
});

//! The input-script parser (`engine::app::script::Script::parse`) on arbitrary text: it
//! returns a script or an error naming a line, never panics.
#![no_main]

use std::path::Path;

use engine::app::script::Script;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return; // Script::load rejects non-UTF-8 before parse (file_input::text)
    };
    match Script::parse(text, Path::new("fuzz.txt")) {
        Ok(script) => {
            // Sorted by step, and every step's events are reachable through `at`.
            assert!(script.events.windows(2).all(|w| w[0].0 <= w[1].0));
            if let Some(&(step, _)) = script.events.first() {
                assert!(script.at(step).count() >= 1);
            }
        }
        Err(e) => {
            let shown = e.to_string();
            assert!(shown.starts_with("fuzz.txt"), "{shown}");
            let lines = text
                .strip_prefix('\u{feff}')
                .unwrap_or(text)
                .lines()
                .count();
            assert!(e.line >= 1 && e.line <= lines.max(1), "{shown}");
        }
    }
});

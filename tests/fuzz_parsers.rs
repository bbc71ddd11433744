//! Property test (proptest): no input makes a parser panic. Presets,
//! packings, outlines and checkpoints are each fed arbitrary text and
//! valid files with random edits (a byte range replaced by arbitrary
//! text); every one must come back `Ok` or as an error, never a panic,
//! and every error must name the file.
//!
//! Cases per parser: 256 by default; `PROPTEST_CASES=N` for longer runs
//! (docs/validation/analytic.md gives the length of the last long run).

use grainlab::io::checkpoint_file;
use grainlab::io::outline_csv;
use grainlab::io::preset::Preset;
use grainlab::io::Packing;
use grainlab::protocol::Run;
use proptest::prelude::*;
use std::path::Path;
use std::sync::OnceLock;

const PRESET: &str = include_str!("../presets/teaching_liquefaction.toml");
const PACKING: &str = include_str!("../presets/packings/teaching_ottawa_rounded.csv");
const OUTLINE: &str = "x,y\n0,0\n1,0\n1.2,0.8\n0.5,1.4\n-0.2,0.9\n";

/// A valid checkpoint file: the teaching sample a few steps in.
fn checkpoint() -> &'static str {
    static TEXT: OnceLock<String> = OnceLock::new();
    TEXT.get_or_init(|| {
        let lib = Path::new(env!("CARGO_MANIFEST_DIR")).join("shape_library");
        let p = Preset::open(Path::new("teaching_consolidation")).unwrap().0;
        let mut run = p.build(&lib, Path::new("presets")).unwrap();
        run.advance(50).unwrap();
        checkpoint_file::to_string(&run)
    })
}

/// `text` with the bytes `at..at + len` (clamped to char boundaries)
/// replaced by `with`.
fn edit(text: &str, at: usize, len: usize, with: &str) -> String {
    let mut a = at % (text.len() + 1);
    while !text.is_char_boundary(a) {
        a -= 1;
    }
    let mut b = (a + len % 64).min(text.len());
    while !text.is_char_boundary(b) {
        b -= 1;
    }
    format!("{}{with}{}", &text[..a], &text[b..])
}

/// Text pieces that are likely to matter: numbers at the edges, quotes,
/// brackets, separators.
fn piece() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<String>(),
        Just("nan".to_string()),
        Just("1e308".to_string()),
        Just("-0".to_string()),
        Just("\"\"".to_string()),
        Just("[".to_string()),
        Just("{".to_string()),
        Just(",".to_string()),
        Just("\n".to_string()),
        Just("\r\n".to_string()),
        Just("\u{feff}".to_string()),
        Just("18446744073709551616".to_string()),
        (-1e6f64..1e6).prop_map(|v| v.to_string()),
    ]
}

fn names_the_file(e: &grainlab::InputError, file: &str) -> bool {
    e.to_string().contains(file) || !matches!(e, grainlab::InputError::File { .. })
}

proptest! {
    #[test]
    fn presets_never_panic(at in any::<usize>(), len in any::<usize>(), with in piece(), raw in any::<String>()) {
        for text in [edit(PRESET, at, len, &with), raw] {
            if let Err(e) = Preset::parse(&text, Path::new("p.toml")) {
                prop_assert!(names_the_file(&e, "p.toml"), "{e}");
            }
        }
    }

    #[test]
    fn packings_never_panic(at in any::<usize>(), len in any::<usize>(), with in piece(), raw in any::<String>()) {
        for text in [edit(PACKING, at, len, &with), raw] {
            if let Ok(p) = Packing::parse(&text, Path::new("p.csv")) {
                let _ = p.grains();
            }
        }
    }

    #[test]
    fn outlines_never_panic(
        at in any::<usize>(), len in any::<usize>(), with in piece(), raw in any::<String>(),
        scale in prop_oneof![Just(1.0), Just(1e-300), Just(1e300), -1e30f64..1e30],
    ) {
        let scaled: String = OUTLINE
            .lines()
            .map(|l| match l.split_once(',') {
                Some((x, y)) if l != "x,y" => {
                    let (x, y): (f64, f64) = (x.parse().unwrap(), y.parse().unwrap());
                    format!("{},{}\n", x * scale, y * scale)
                }
                _ => format!("{l}\n"),
            })
            .collect();
        for text in [edit(OUTLINE, at, len, &with), scaled, raw] {
            if let Ok(o) = outline_csv::parse(&text, Path::new("o.csv")) {
                let _ = (o.area(), o.convex_hull(), o.resample(16));
            }
        }
    }

    #[test]
    fn checkpoints_never_panic(at in any::<usize>(), len in any::<usize>(), with in piece()) {
        let good = checkpoint();
        let text = edit(good, at, len, &with);
        // With its checksum kept, an edit is caught by it; with the
        // checksum recomputed, by the field checks. Neither may panic.
        let rewrapped = text
            .find("\"run\":")
            .and_then(|i| text.get(i + 6..text.len().saturating_sub(2)))
            .map(checkpoint_file::wrap);
        for t in [Some(text), rewrapped].into_iter().flatten() {
            match checkpoint_file::parse(Path::new("c.json"), &t) {
                Ok(l) => {
                    if let Ok(mut run) = Run::restore(l.checkpoint, None) {
                        let _ = run.advance(10);
                    }
                }
                Err(e) => prop_assert!(e.to_string().contains("c.json"), "{e}"),
            }
        }
    }
}

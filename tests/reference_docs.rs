//! Contract: the reference documents cannot drift from the code.
//! `docs/reference/presets.md` is exactly what `grainlab presets
//! --reference` prints (generated from the preset structs).
//! `docs/reference/outputs.md` says what a run writes. Its `history.csv` table lists the writer's columns, in
//! the writer's order; its `summary.json` tables name every key of a real
//! summary, of each stage result and of the liquefaction record, and no
//! key the writer does not write.

use grainlab::io::preset::Preset;
use grainlab::protocol::history::HEADER;
use std::collections::BTreeSet;
use std::path::Path;

fn doc() -> String {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/docs/reference/outputs.md"
    ))
    .unwrap()
}

/// The backticked names in the first column of the table that follows the
/// line starting with `after` (a heading or a lead-in), in order.
fn first_column(doc: &str, after: &str) -> Vec<String> {
    let start = doc
        .lines()
        .position(|l| l.starts_with(after))
        .unwrap_or_else(|| panic!("outputs.md has no line starting {after:?}"));
    let mut names = Vec::new();
    let mut in_table = false;
    for line in doc.lines().skip(start + 1) {
        if line.starts_with('|') {
            in_table = true;
            let cell = line.split('|').nth(1).unwrap_or("");
            for part in cell.split('`').skip(1).step_by(2) {
                if part != "column" && part != "key" {
                    names.push(part.to_string());
                }
            }
        } else if in_table {
            break;
        }
    }
    names
}

#[test]
fn history_columns_are_the_writers_in_order() {
    let documented = first_column(&doc(), "## `history.csv`");
    let written: Vec<String> = HEADER.split(',').map(String::from).collect();
    assert_eq!(
        documented, written,
        "docs/reference/outputs.md lists the history.csv columns of protocol::history::HEADER"
    );
}

fn keys(v: &serde_json::Value) -> BTreeSet<String> {
    v.as_object().unwrap().keys().cloned().collect()
}

fn documented(doc: &str, after: &str) -> BTreeSet<String> {
    first_column(doc, after).into_iter().collect()
}

#[test]
fn summary_keys_are_documented() {
    let text = r#"
name = "reference test"
seed = 2
[sample]
material = "circles"
width = 2e-3
height = 2e-3
[preparation]
method = "compaction"
max_cycles = 0
[consolidation]
p0 = 40e3
[[stage]]
kind = "cyclic"
csr = 1.5
max_cycles = 1
"#;
    let lib = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/shape_library"));
    let mut run = Preset::parse(text, Path::new("reference.toml"))
        .unwrap()
        .build(lib, Path::new("."))
        .unwrap();
    run.run_to_end().unwrap();
    let summary = grainlab::io::output::summary(&run, "t", "t.toml", 2, "finished", 0.0);
    let doc = doc();
    // Walls, so no `boundary`/`cell`: those are documented for periodic runs.
    let mut top = documented(&doc, "The top-level keys:");
    for periodic_only in ["boundary", "cell"] {
        assert!(top.remove(periodic_only), "{periodic_only} is documented");
    }
    assert_eq!(keys(&summary), top, "summary.json's top-level keys");
    let stage = &summary["stages"][0];
    assert_eq!(
        keys(stage),
        documented(&doc, "Each entry of `stages`:"),
        "a stage result's keys"
    );
    assert_eq!(
        keys(&summary["liquefaction"]),
        documented(&doc, "`liquefaction`:"),
        "the liquefaction record's keys"
    );
}

#[test]
fn the_preset_reference_is_the_generated_one() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/reference/presets.md");
    let committed = std::fs::read_to_string(path).unwrap();
    let generated = grainlab::io::preset::reference::markdown();
    assert!(
        committed == generated,
        "docs/reference/presets.md is stale: regenerate it with\n  grainlab presets --reference > docs/reference/presets.md"
    );
}

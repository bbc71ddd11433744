#!/usr/bin/env bash
# Do two commits give the same outputs, bit for bit, on every shipped preset
# and on presets/sweep_quick.toml? For refactors (issue 12).
#
# usage: benches/same_outputs.sh OLD NEW      (commits, or WORKTREE for the
#                                              uncommitted tree)
# Each side is built in its own target directory under target/same_outputs/,
# runs every preset of presets/ (not the sweep files) headless with
# `grainlab run --quiet`, and `grainlab sweep presets/sweep_quick.toml`.
# Outputs of a commit are kept there, so a second comparison against the same
# commit does not rerun it. Then benches/same_outputs.py compares:
# summary.json (wall-clock times and the version aside), history.csv (on the
# columns both have), final_state.json (the simulation part when the run
# part's layout changed), csr_n.csv and every sweep job's summary and history.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
[ $# -eq 2 ] || { echo "usage: $0 OLD NEW (commits or WORKTREE)" >&2; exit 2; }
base=$here/target/same_outputs
mkdir -p "$base"
. "$here/benches/patched_build.sh"

outputs_of() {  # $1: commit or WORKTREE; prints the directory of its outputs
  local rev=$1 key src
  local line
  line=$(commit_source "$base" "$rev") || exit
  read -r key src <<<"$line"
  if [ "$rev" = WORKTREE ]; then rm -rf "$base/$key/out"; fi
  local out=$base/$key/out
  if [ -f "$out/.complete" ]; then echo "$out"; return; fi
  mkdir -p "$out"
  (cd "$src" && CARGO_TARGET_DIR=$base/$key/target cargo build --release --quiet) >&2
  local bin=$base/$key/target/release/grainlab
  for p in "$src"/presets/*.toml; do
    name=$(basename "$p" .toml)
    case $name in sweep_*) continue ;; esac
    echo "  $key: $name" >&2
    (cd "$src" && "$bin" run "presets/$name.toml" --out "$out/$name" --quiet) >&2 || echo "  ($name failed: compared as it is)" >&2
  done
  echo "  $key: sweep_quick" >&2
  (cd "$src" && "$bin" sweep presets/sweep_quick.toml --out "$out/sweep_quick" --jobs 2) >&2 || echo "  (sweep failed: compared as it is)" >&2
  touch "$out/.complete"
  echo "$out"
}

old=$(outputs_of "$1")
new=$(outputs_of "$2")
python3 "$here/benches/same_outputs.py" "$old" "$new"

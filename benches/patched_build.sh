# Sourced by benches/periodic_parts.sh and benches/contact_tries.sh:
# patched_build DIR TARGET PATCH... builds the committed tree (HEAD) with
# the given patch files applied (none: HEAD as it is) into DIR/grainlab,
# sharing the cargo target directory TARGET; a binary already in DIR is
# kept. Expects $here (the repository) to be set.
patched_build() {
  local dir=$1 target=$2 p; shift 2
  [ -x "$dir/grainlab" ] && return
  rm -rf "$dir/tree"; mkdir -p "$dir/tree"
  git -C "$here" archive HEAD | tar -x -C "$dir/tree"
  for p in "$@"; do
    # Outside any repository (the tree sits inside this one's target/).
    (cd "$dir/tree" && GIT_DIR=/nonexistent git apply "$p") || {
        echo "$(basename "$p") no longer applies to HEAD ($(git -C "$here" rev-parse --short=12 HEAD)): remake it" >&2; exit 1; }
  done
  echo "building $(basename "$dir")" >&2
  (cd "$dir/tree" && CARGO_TARGET_DIR=$target cargo build --release --quiet)
  cp "$target/release/grainlab" "$dir/grainlab"
}

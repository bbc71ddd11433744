# Sourced by the bench scripts that build other trees than the checkout.
#
# bench_args NAME ROUNDS [ARG...] reads the usage they share, `[ROUNDS]
# [STEPS] [PACKING.csv ...]`: sets $rounds (default ROUNDS), $steps
# (default 2000) and the array packings (the rest, empty when none), and
# stops the script with status 2, naming NAME, on a ROUNDS below 1.
bench_args() {
  local name=$1 default=$2; shift 2
  rounds=${1:-$default}; steps=${2:-2000}; shift 2 || shift $# || true
  [ "$rounds" -ge 1 ] 2>/dev/null || { echo "$name: ROUNDS must be 1 or more, not '$rounds'" >&2; exit 2; }
  packings=("$@")
}

#
# patched_build DIR TARGET PATCH... builds the committed tree ($BASE, HEAD
# when unset) with the given patch files applied (none: as it is) into
# DIR/grainlab, sharing the cargo target directory TARGET; a binary
# already in DIR is kept. Expects $here (the repository) to be set.
patched_build() {
  local dir=$1 target=$2 p; shift 2
  [ -x "$dir/grainlab" ] && return
  rm -rf "$dir/tree"; mkdir -p "$dir/tree"
  git -C "$here" archive "${BASE:-HEAD}" | tar -x -C "$dir/tree"
  for p in "$@"; do
    # Outside any repository (the tree sits inside this one's target/).
    (cd "$dir/tree" && GIT_DIR=/nonexistent git apply "$p") || {
        echo "$(basename "$p") no longer applies to ${BASE:-HEAD} ($(git -C "$here" rev-parse --short=12 "${BASE:-HEAD}")): remake it" >&2; exit 1; }
  done
  echo "building $(basename "$dir")" >&2
  (cd "$dir/tree" && CARGO_TARGET_DIR=$target cargo build --release --quiet)
  cp "$target/release/grainlab" "$dir/grainlab"
}

# patch_variants DIR PATCHDIR VARIANT... builds each variant into
# DIR/<commit>/<variant>/grainlab (sharing DIR/target): "head" is the
# commit ($BASE, HEAD when unset) as it is, any other name the commit with
# PATCHDIR/<name>.patch applied. Sets $rev.
patch_variants() {
  local base=$1 patches=$2 v; shift 2
  rev=$(git -C "$here" rev-parse --short=12 --verify --quiet "${BASE:-HEAD}^{commit}") || {
      echo "no commit '${BASE:-HEAD}' in $here" >&2; exit 2; }
  for v in "$@"; do
    if [ "$v" = head ]; then
      patched_build "$base/$rev/$v" "$base/target"
    else
      patched_build "$base/$rev/$v" "$base/target" "$patches/$v.patch"
    fi
  done
}

# commit_source BASE REV: prints the key of REV (WORKTREE: "worktree")
# and the directory of its source, BASE/<key>/src, extracted from git once
# (WORKTREE: the repository itself); "KEY SRC" on one line. An unknown
# REV is refused (status 2).
commit_source() {
  local base=$1 rev=$2 key src
  if [ "$rev" = WORKTREE ]; then
    echo "worktree $here"; return
  fi
  key=$(git -C "$here" rev-parse --short=12 --verify --quiet "$rev^{commit}") || {
    echo "no commit '$rev' in $here" >&2; return 2; }
  src=$base/$key/src
  if [ ! -d "$src" ]; then
    mkdir -p "$src.part"
    git -C "$here" archive "$key" | tar -x -C "$src.part" || return 1
    mv "$src.part" "$src"
  fi
  echo "$key $src"
}

# commit_binary BASE REV: builds REV (a commit, or WORKTREE: the tree as
# it is, rebuilt each time) once into BASE/<key>/grainlab and prints that
# path.
commit_binary() {
  local base=$1 rev=$2 key src line
  line=$(commit_source "$base" "$rev") || exit
  read -r key src <<<"$line"
  if [ "$rev" = WORKTREE ] || [ ! -x "$base/$key/grainlab" ]; then
    echo "building $rev" >&2
    (cd "$src" && CARGO_TARGET_DIR=$base/$key/target cargo build --release --quiet) >&2
    cp "$base/$key/target/release/grainlab" "$base/$key/grainlab"
  fi
  echo "$base/$key/grainlab"
}

# variant_rounds DIR ROUNDS STEPS PACKING VARIANT...: ROUNDS rounds of
# `grainlab bench --packing PACKING --steps STEPS --json`, the variants
# built by patch_variants DIR in turn each round; prints "VARIANT JSON"
# lines. $BENCH_ARGS, when set, is added to each bench command (e.g.
# "--threads 2").
variant_rounds() {
  local base=$1 rounds=$2 steps=$3 csv=$4 r v; shift 4
  for r in $(seq "$rounds"); do
    for v in "$@"; do
      printf '%s ' "$v"
      # shellcheck disable=SC2086 # the extra arguments are words
      "$base/$rev/$v/grainlab" bench --packing "$csv" --steps "$steps" --json ${BENCH_ARGS:-}
    done
  done
}

# variant_tables DIR ROUNDS STEPS "VARIANT..." PACKING...: variant_rounds
# on each packing, printed as a table by benches/variant_table.py.
variant_tables() {
  local base=$1 rounds=$2 steps=$3 variants=$4 csv; shift 4
  for csv in "$@"; do
    # shellcheck disable=SC2086 # the variants are words
    variant_rounds "$base" "$rounds" "$steps" "$csv" $variants |
      python3 "$here/benches/variant_table.py" "$(basename "$csv" .csv)"
  done
}

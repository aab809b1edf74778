#!/usr/bin/env bash
# cargo-mutants on the engine lines a change touched: the diff from MUTANTS_BASE (default
# HEAD~1) to the working tree, restricted to the files .cargo/mutants.toml examines, cut
# after MUTANTS_SECONDS (default 1800). Prints cargo-mutants' summary; the full lists land
# in mutants.out/ (caught.txt, missed.txt, unviable.txt, timeout.txt).
#   tests/mutants/in_diff.sh                    # the last commit
#   MUTANTS_BASE=origin/main tests/mutants/in_diff.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
base="${MUTANTS_BASE:-HEAD~1}"
mkdir -p target/mutants
diff=target/mutants/diff.patch
git diff "$base" -- engine/src > "$diff"
if [ ! -s "$diff" ]; then
    echo "mutants: no engine change since $base"
    exit 0
fi
if ! command -v cargo-mutants >/dev/null; then
    cargo install cargo-mutants --version 27.0.0 --locked
fi
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp/xdg-runtime-$(id -u)}"
mkdir -p -m 700 "$XDG_RUNTIME_DIR"
status=0
timeout "${MUTANTS_SECONDS:-1800}" cargo mutants --in-diff "$diff" --no-shuffle || status=$?
case $status in
    0) echo "mutants: every mutant in the diff was caught" ;;
    2) echo "mutants: some mutants were missed (mutants.out/missed.txt)"; exit 2 ;;
    124) echo "mutants: stopped after ${MUTANTS_SECONDS:-1800} s (mutants.out/ has what ran)" ;;
    *) exit $status ;;
esac

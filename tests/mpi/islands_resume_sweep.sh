#!/bin/sh
# A paused and resumed island run equals an uninterrupted one wherever it pauses: for each config,
# on two ranks, the uninterrupted run, then one paused after each generation from the first to the
# one before the last (before, at and after every migration) and resumed, and one paused twice at
# migrations; alpha.json, history.csv and islands.csv compared byte for byte.
# Usage: islands_resume_sweep.sh MPIRUN JOINTLY CONFIG...
set -eu
mpirun=$1 jointly=$2
shift 2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
islands() {  # CONFIG DIR [OPTION...]
  config=$1 dir=$2
  shift 2
  "$mpirun" -q -n 2 --oversubscribe "$jointly" evolve --config "$config" --islands --out "$work/$dir" "$@" \
    >"$work/out.txt" 2>"$work/err.txt" || fail "$dir ($*): $(grep -v '^\[#' "$work/err.txt" | tail -n 3)"
}
same() { for f in alpha.json history.csv islands.csv; do cmp -s "$work/$1/$f" "$work/$2/$f" || fail "$1/$f differs from $2/$f"; done; }
setting() { sed -n "s/.*\"$1\": *\([0-9]*\).*/\1/p" "$2"; }  # KEY CONFIG: the config's number at KEY

passed=0
for config in "$@"; do
  name=$(basename "$config" .json)
  generations=$(setting generations "$config") every=$(setting every "$config")
  [ "$generations" -gt 1 ] && [ "$every" -gt 0 ] || fail "$config: expected generations > 1 and migration.every > 0"
  islands "$config" "$name"
  # The sweep means something only if migrants arrive: island 1's rows with migrants in.
  [ "$(awk -F, '$1 == 1 && $6 > 0' "$work/$name/islands.csv" | wc -l)" -gt 0 ] || fail "$name: no migration in islands.csv"
  pause=1
  while [ "$pause" -lt "$generations" ]; do
    dir=$name-paused-$pause
    islands "$config" "$dir" --pause-after "$pause"
    [ ! -e "$work/$dir/alpha.json" ] || fail "$dir: a paused run wrote alpha.json"
    islands "$config" "$dir" --resume
    same "$name" "$dir"
    passed=$((passed + 1))
    pause=$((pause + 1))
  done
  dir=$name-paused-twice
  islands "$config" "$dir" --pause-after "$every"
  islands "$config" "$dir" --resume --pause-after "$every"
  islands "$config" "$dir" --resume
  same "$name" "$dir"
  passed=$((passed + 1))
done
echo "islands_resume_sweep: $passed passed, 0 failed"

#!/bin/sh
# `jointly evolve --islands` end to end on two ranks: the same bytes for 1 and 2 threads per rank,
# a paused and resumed run equal to an uninterrupted one, and a resume under fewer or more ranks
# than the checkpoints' islands refused with one line and exit status 2, leaving no result behind
# (under more, the rank without a checkpoint says nothing, in particular not that it starts afresh).
# Usage: islands_cli.sh MPIRUN JOINTLY CONFIG
set -eu
mpirun=$1 jointly=$2 config=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
islands() {  # RANKS DIR [OPTION...]
  ranks=$1 dir=$2
  shift 2
  "$mpirun" -q -n "$ranks" --oversubscribe "$jointly" evolve --config "$config" --islands --out "$work/$dir" "$@"
}
fail() { echo "FAIL: $*"; exit 1; }
same() { for f in alpha.json history.csv islands.csv; do cmp -s "$work/$1/$f" "$work/$2/$f" || fail "$1/$f differs from $2/$f"; done; }

islands 2 one --threads 1 >/dev/null 2>&1
islands 2 two --threads 2 >/dev/null 2>&1
same one two
grep -q '^1,4,' "$work/one/islands.csv" || fail "islands.csv has no row for island 1 at generation 4"
grep -q '"island": ' "$work/one/alpha.json" || fail "alpha.json does not say which island the champion came from"

islands 2 paused --pause-after 1 >/dev/null 2>&1
[ ! -e "$work/paused/alpha.json" ] || fail "a paused run wrote alpha.json"
cp -r "$work/paused" "$work/other_count"
cp -r "$work/paused" "$work/more_ranks"
islands 2 paused --resume >/dev/null 2>&1
same one paused

status=0
islands 1 other_count --resume >"$work/out.txt" 2>"$work/err.txt" || status=$?
[ "$status" -eq 2 ] || fail "a resume on 1 island of a 2-island checkpoint exited with $status, not 2"
[ "$(wc -l <"$work/err.txt")" -eq 1 ] || fail "expected one line on stderr, got: $(cat "$work/err.txt")"
grep -q "mpirun -n 2" "$work/err.txt" || fail "the message does not say how to resume: $(cat "$work/err.txt")"
[ ! -e "$work/other_count/alpha.json" ] || fail "a refused resume wrote alpha.json"
status=0
islands 3 more_ranks --resume >"$work/out.txt" 2>"$work/err.txt" || status=$?
[ "$status" -eq 2 ] || fail "a resume on 3 islands of a 2-island checkpoint exited with $status, not 2"
[ "$(wc -l <"$work/err.txt")" -eq 1 ] || fail "expected one line on stderr, got: $(cat "$work/err.txt")"
grep -q "mpirun -n 2" "$work/err.txt" || fail "the message does not say how to resume: $(cat "$work/err.txt")"
! grep -q "starting afresh" "$work/out.txt" "$work/err.txt" || fail "a refused resume said it starts afresh"
[ ! -e "$work/more_ranks/alpha.json" ] || fail "a refused resume on 3 islands wrote alpha.json"
echo "islands_cli: 5 passed, 0 failed"

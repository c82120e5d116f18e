#!/usr/bin/env bash
# fleet-mpi's command line under mpirun: usage errors exit 2, input errors exit 1 with the
# failing rank's message and leave no file, a run writes a .pvtp and its pieces, --gather one
# file with the same triangle count, --stats valid JSON.
# Usage: fleet_mpi_cli.sh MPIEXEC FLEET_MPI FLEET
set -u
mpiexec=$1 fleet_mpi=$2 fleet=$3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
run() { "$mpiexec" -np 3 --oversubscribe "$fleet_mpi" "$@"; }

run --value 0 >"$dir/out" 2>&1; [ $? -eq 2 ] || fail "no input should exit 2"
grep -q "no input" "$dir/out" || fail "no input: message: $(cat "$dir/out")"
run --gen tangle --dims 40,40,40 >"$dir/out" 2>&1; [ $? -eq 2 ] || fail "no value should exit 2"
run --gen tangle --dims 40,40,40 --value 0 --decompose cubes >"$dir/out" 2>&1
[ $? -eq 2 ] || fail "bad --decompose should exit 2"

run "$dir/missing.raw" --value 0 -o "$dir/m.pvtp" >"$dir/out" 2>&1; [ $? -eq 1 ] || fail "missing file should exit 1"
grep -q "does not exist" "$dir/out" || fail "missing file: message: $(cat "$dir/out")"
ls "$dir"/m* >/dev/null 2>&1 && fail "a failed run left files: $(ls "$dir")"

run --gen tangle --dims 40,40,3 --value 0 -o "$dir/s.pvtp" >"$dir/out" 2>&1
[ $? -eq 1 ] || fail "3 slabs of 2 cell layers should exit 1"
grep -q "cell layers" "$dir/out" || fail "too thin: message: $(cat "$dir/out")"
ls "$dir"/s* >/dev/null 2>&1 && fail "a failed run left files: $(ls "$dir")"

"$fleet" gen tangle --dims 50,45,40 -o "$dir/t.raw" >/dev/null || fail "fleet gen"
"$fleet" contour "$dir/t.raw" --value 0 -o "$dir/serial.vtp" >"$dir/serial" 2>&1 || fail "fleet contour"
tris=$(sed -n 's/.*-> \([0-9]*\) triangles.*/\1/p' "$dir/serial")
run "$dir/t.raw" --value 0 -o "$dir/p.pvtp" --stats "$dir/p.json" >"$dir/out" 2>&1 || fail "pvtp run: $(cat "$dir/out")"
for r in 0 1 2; do [ -s "$dir/p_$r.vtp" ] || fail "piece $r missing"; done
grep -q "total: .* $tris triangles" "$dir/out" || fail "pvtp run: expected $tris triangles: $(cat "$dir/out")"
/usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); assert d['ranks']==3 and len(d['per_rank'])==3 and d['triangles']==int(sys.argv[2])" "$dir/p.json" "$tris" || fail "stats JSON"
run "$dir/t.raw" --value 0 --decompose block --gather -o "$dir/g.ply" -q >"$dir/out" 2>&1 || fail "gather run: $(cat "$dir/out")"
[ -s "$dir/g.ply" ] || fail "gathered file missing"
head -c 300 "$dir/g.ply" | grep -q "element face $tris" || fail "gathered PLY has not $tris faces"
run "$dir/t.raw" --value 0 -o "$dir/p.vtp" >"$dir/out" 2>&1; [ $? -eq 1 ] || fail "pieces to .vtp without --gather should exit 1"

[ $fails -eq 0 ] && echo "fleet-mpi CLI: all checks passed"
exit $fails

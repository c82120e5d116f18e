#!/usr/bin/env bash
# Compares two builds' contouring output byte for byte: fleet gen makes small volumes of several
# fields and scalar types, both fleet binaries contour them with normals, gradients and scalars,
# and the .vtp files must be identical. For optimizations that claim "bitwise the same output".
#
#   scripts/compare_outputs.sh NEW_FLEET OLD_FLEET [SIZE]
#
# NEW_FLEET, OLD_FLEET: paths to the two builds' fleet commands (for example build/release/src/
# cli/fleet and the same in a worktree of the previous commit). SIZE: samples per axis (70).
# Exits 1 if any output differs, 2 on a usage error.
set -euo pipefail
if [[ $# -lt 2 ]]; then
  sed -n '2,9p' "$0" >&2
  exit 2
fi
new=$1 old=$2 size=${3:-70}
for f in "$new" "$old"; do
  [[ -x $f ]] || { echo "not an executable: $f" >&2; exit 2; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
while read -r field type value; do
  vol="$work/${field}_${type}.vti"
  "$new" gen "$field" --size "$size" --type "$type" -o "$vol" > /dev/null
  # With scalars, and with normals or gradients alone (a pass-4 path specialized for "no extra
  # arrays" would otherwise go unchecked).
  for arrays in "--normals --gradients --scalars" "--normals" "--gradients"; do
    # shellcheck disable=SC2086
    "$new" contour "$vol" -v "$value" $arrays -o "$work/new.vtp" --quiet
    # shellcheck disable=SC2086
    "$old" contour "$vol" -v "$value" $arrays -o "$work/old.vtp" --quiet
    if cmp -s "$work/new.vtp" "$work/old.vtp"; then
      echo "same    $field $type at $value, $arrays ($(stat -c %s "$work/new.vtp") bytes)"
    else
      echo "DIFFER  $field $type at $value, $arrays"
      status=1
    fi
  done
done <<'CASES'
gyroid float32 0.1
sphere uint8 100
tangle int16 5
wavelet uint16 40000
wavelet float32 150
marschner_lobb float32 0.5
noise int8 0
gyroid float64 0.2
sphere int32 100
CASES
exit $status

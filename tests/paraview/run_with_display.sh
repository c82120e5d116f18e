#!/bin/sh
# Runs "$@" under xvfb-run on a display of its own. When the X server could not be reached (the
# one failure that is not the test's: xvfb-run -a can race another test for a display number),
# runs it once more on another; a failed check fails again and is reported as is.
out=$(mktemp)
trap 'rm -f "$out"' EXIT
for display in 150 170; do
  xvfb-run -a -n "$display" -s "-screen 0 1024x768x24" "$@" > "$out" 2>&1
  rc=$?
  if ! grep -q "bad X server connection\|Xvfb failed to start\|cannot open display\|no Qt platform plugin could be initialized" "$out"; then
    break
  fi
  echo "run_with_display: no X server on display $display; once more on another"
done
cat "$out"
exit "$rc"

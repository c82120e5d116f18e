#!/bin/sh
# Runs "$@" with DISPLAY on an Xvfb server of its own (ParaView renders through GLX), on the
# first free display number from 150, stopped after. On this project's loaded 2-core machines
# ParaView's first connection to a running Xvfb fails now and then ("bad X server connection",
# or Qt's "could not connect to display": about one run in six while two fuzzers ran; once, after
# two such failures, a crash inside XSync, the connection lost as the window opened); such a
# run, which has not drawn anything yet, is run again on a fresh server, up to five times. A
# failed check fails every time and is reported as is.
out=$(mktemp)
trap 'rm -f "$out"' EXIT
for attempt in 1 2 3 4 5; do
  display=150
  while [ -e "/tmp/.X${display}-lock" ] || [ -e "/tmp/.X11-unix/X${display}" ]; do
    display=$((display + 1))
  done
  Xvfb ":${display}" -screen 0 1024x768x24 -nolisten tcp > /dev/null 2>&1 &
  server=$!
  tries=0
  while [ ! -S "/tmp/.X11-unix/X${display}" ]; do  # ready when its socket is there
    tries=$((tries + 1))
    if [ "$tries" -gt 100 ] || ! kill -0 "$server" 2> /dev/null; then
      echo "run_with_display: Xvfb did not start on :${display}" >&2
      exit 1
    fi
    sleep 0.1
  done
  DISPLAY=":${display}" "$@" > "$out" 2>&1
  rc=$?
  kill "$server" 2> /dev/null
  wait "$server" 2> /dev/null
  if ! grep -q "bad X server connection\|could not connect to display\|no Qt platform plugin could be initialized\| XSync + " "$out"; then
    break
  fi
  echo "run_with_display: no connection to the X server on :${display} (attempt ${attempt})"
done
cat "$out"
exit "$rc"

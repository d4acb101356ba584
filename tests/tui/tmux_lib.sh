# tmux_lib.sh: what the terminal tests share (sourced after sock and case_name are set):
# a failure that shows the pane and ends the tmux server, the pane's text, and waits that
# poll the pane with a generous timeout (no fixed sleeps, for loaded machines).
fail() {
  echo "FAIL $case_name: $*" >&2
  echo "--- pane:" >&2
  tmux -L "$sock" capture-pane -p >&2 2>/dev/null
  tmux -L "$sock" kill-server 2>/dev/null
  exit 1
}
pane() { tmux -L "$sock" capture-pane -p 2>/dev/null; }
# wait_for PATTERN [SECONDS]: poll the pane until grep -E finds PATTERN
wait_for() {
  local deadline=$((SECONDS + ${2:-30}))
  while [ $SECONDS -lt $deadline ]; do
    pane | grep -qE -- "$1" && return 0
    sleep 0.2
  done
  return 1
}
# wait_gone PATTERN [SECONDS]: poll the pane until PATTERN is no longer on it
wait_gone() {
  local deadline=$((SECONDS + ${2:-30}))
  while [ $SECONDS -lt $deadline ]; do
    pane | grep -qE -- "$1" || return 0
    sleep 0.2
  done
  return 1
}
# press KEY PATTERN MESSAGE: send one key (a tmux key name), then wait for PATTERN on the pane,
# or fail with MESSAGE
press() {
  tmux -L "$sock" send-keys "$1"
  wait_for "$2" || fail "$3"
}
# press_gone KEY PATTERN MESSAGE: the same, waiting for PATTERN to leave the pane
press_gone() {
  tmux -L "$sock" send-keys "$1"
  wait_gone "$2" || fail "$3"
}

# Sourced by the package tests: `check WHAT COMMAND...` runs the command and
# logs "ok: WHAT" or "FAIL: WHAT" (then fail=1) through the caller's log().
fail=0
check() {
  local what=$1
  shift
  if "$@"; then
    log "ok: $what"
  else
    log "FAIL: $what"
    fail=1
  fi
}

# Sourced by the shell tests: check NAME COMMAND... counts COMMAND's success; finish prints the
# tally and fails the script if any check failed.
pass=0 fail=0
check() {
  local name=$1; shift
  if "$@"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $name" >&2; fi
}
finish() {
  echo "$pass passed, $fail failed"
  [ "$fail" -eq 0 ]
}

# Sourced by the command-line tests after check.sh: expect CODE "message substring" ARGS...
# runs "$sc" ARGS (sc: the surfcast executable), and counts it passed where it exits CODE and
# its stderr or stdout holds the substring. Its output goes to "$tmp/out" and "$tmp/err".
expect() {
  local code=$1 says=$2; shift 2
  "$sc" "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [ "$rc" -eq "$code" ] && grep -qF -- "$says" "$tmp/err" "$tmp/out"; then
    pass=$((pass + 1))
  else
    fail=$((fail + 1))
    echo "FAIL: surfcast $* -> exit $rc (want $code), stderr: $(head -c 400 "$tmp/err")" >&2
  fi
}

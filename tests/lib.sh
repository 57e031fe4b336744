# Shared by the CLI test scripts (sourced from the repository root):
#   sh tests/cli_X.sh BUILD
# gives $bin, a scratch $tmp removed on exit, pass/fail/skip counters with
# ok/bad/skipped and the summary line,
# and the two expectations every verb is held to. RIDEFRF_WRAP (e.g.
# "valgrind --error-exitcode=3 -q") is prepended to the binary; each run is
# limited to ${limit:-60} seconds, so a hang is a failure, not a stall.
build=${1:-build}
bin="$build/ridefrf"
wrap=${RIDEFRF_WRAP:-}
limit=${limit:-60}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0; fail=0; skip=0
ok()  { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*" >&2; }
# skipped REASON: a check that cannot run here is counted and said, never
# passed silently.
skipped() { skip=$((skip + 1)); echo "skipped: $*"; }
# The last line of every test: "N passed, M failed" and ", K skipped" when
# K > 0; the status is non-zero on any failure.
summary() {
    if [ $skip -gt 0 ]; then echo "$pass passed, $fail failed, $skip skipped"
    else echo "$pass passed, $fail failed"; fi
    [ $fail -eq 0 ]
}

# expect_error "message fragment" args...: exit 2, the fragment on stderr,
# nothing on stdout, no hang.
expect_error() {
    want=$1; shift
    # shellcheck disable=SC2086
    timeout "$limit" $wrap "$bin" "$@" >"$tmp/out" 2>"$tmp/err" </dev/null; rc=$?
    if [ $rc -eq 124 ]; then bad "timeout (${limit}s): $*"; return; fi
    if [ $rc -ne 2 ]; then bad "exit $rc (want 2): $* -> $(head -c 300 "$tmp/err")"; return; fi
    if [ -s "$tmp/out" ]; then bad "stdout not empty: $*"; return; fi
    if ! grep -qF -- "$want" "$tmp/err"; then bad "stderr lacks '$want': $* -> $(head -c 300 "$tmp/err")"; return; fi
    ok
}

# expect_ok args...: exit 0 with something on stdout.
expect_ok() {
    # shellcheck disable=SC2086
    timeout "$limit" $wrap "$bin" "$@" >"$tmp/out" 2>"$tmp/err" </dev/null; rc=$?
    [ $rc -eq 0 ] && [ -s "$tmp/out" ] && ok || bad "exit $rc: $* -> $(head -c 300 "$tmp/err")"
}

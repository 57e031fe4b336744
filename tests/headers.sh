# The public headers stay usable from C and C++ as others add to them:
#   sh tests/headers.sh BUILD     (CC and CXX from the environment)
# every include/ridefrf/*.h has an extern "C" guard, is in the umbrella
# header ridefrf/ridefrf.h, and compiles alone as C11 and as C++11 with
# warnings as errors (so each includes what it uses).
. tests/lib.sh
cc=${CC:-cc}
cxx=${CXX:-g++}
umbrella=include/ridefrf/ridefrf.h
for h in include/ridefrf/*.h; do
    b=$(basename "$h")
    [ "$b" = ridefrf.h ] && continue
    # cplx.h only typedefs rf_complex (and includes <complex> in C++, which
    # must not sit inside extern "C"); every other header declares functions.
    if [ "$b" != cplx.h ]; then
        if grep -q '^#ifdef __cplusplus$' "$h" && grep -q '^extern "C" {$' "$h"; then ok
        else bad "$h: no '#ifdef __cplusplus / extern \"C\" {' guard"; fi
    fi
    if grep -q "^#include \"ridefrf/$b\"$" "$umbrella"; then ok
    else bad "$umbrella: lacks #include \"ridefrf/$b\""; fi
    printf '#include "ridefrf/%s"\n#include "ridefrf/%s"\n' "$b" "$b" >"$tmp/h.c"
    if $cc -std=c11 -Wall -Wextra -Wpedantic -Werror -Iinclude -fsyntax-only "$tmp/h.c" 2>"$tmp/err"
    then ok; else bad "$h does not compile alone as C11 ($cc): $(head -c 400 "$tmp/err")"; fi
    cp "$tmp/h.c" "$tmp/h.cpp"
    if $cxx -std=c++11 -Wall -Wextra -Wpedantic -Werror -Iinclude -fsyntax-only "$tmp/h.cpp" 2>"$tmp/err"
    then ok; else bad "$h does not compile alone as C++11 ($cxx): $(head -c 400 "$tmp/err")"; fi
done
# and nothing in the umbrella that is not a header here
for inc in $(sed -n 's/^#include "ridefrf\/\(.*\)"$/\1/p' "$umbrella"); do
    if [ -f "include/ridefrf/$inc" ]; then ok; else bad "$umbrella includes missing ridefrf/$inc"; fi
done
summary

# The shared library beside the static one:
#   sh tests/shared.sh BUILD
# build/libridefrf.so.VERSION has the soname libridefrf.so.MAJOR, the two
# links resolve to it, tests/test_shared needs it (not the static library),
# and `make install` puts all three and the headers under PREFIX/lib and
# PREFIX/include. Without readelf the ELF checks are counted skips.
. tests/lib.sh
v=$(sed -n 's/^#define RIDEFRF_VERSION_STRING "\(.*\)".*/\1/p' include/ridefrf/version.h)
major=${v%%.*}
so="$build/libridefrf.so.$v"
[ -f "$so" ] && ok || bad "$so missing"
[ "$(readlink "$build/libridefrf.so.$major")" = "libridefrf.so.$v" ] && ok ||
    bad "$build/libridefrf.so.$major does not link to libridefrf.so.$v"
[ "$(readlink "$build/libridefrf.so")" = "libridefrf.so.$major" ] && ok ||
    bad "$build/libridefrf.so does not link to libridefrf.so.$major"
if command -v readelf >/dev/null 2>&1; then
    readelf -d "$so" | grep -q "(SONAME).*\[libridefrf.so.$major\]" && ok ||
        bad "soname of $so is not libridefrf.so.$major: $(readelf -d "$so" | grep SONAME)"
    readelf -d "$build/tests/test_shared" | grep -q "(NEEDED).*\[libridefrf.so.$major\]" && ok ||
        bad "test_shared does not need libridefrf.so.$major"
    readelf -s --wide "$build/tests/test_shared" | grep -q ' FUNC .* GLOBAL .* UND rf_frf_eval' && ok ||
        bad "test_shared has rf_frf_eval inside (linked statically?)"
    readelf --dyn-syms --wide "$so" | grep -q ' FUNC .* GLOBAL .* rf_version$' && ok ||
        bad "$so does not export rf_version"
else
    skipped "readelf missing: soname and dynamic linking of test_shared not checked"
fi
"$build/tests/test_shared" >"$tmp/out" 2>&1 && ok || bad "test_shared: $(cat "$tmp/out")"
# make install into a scratch root (nothing is rebuilt: the build is done)
make -s install BUILD="$build" DESTDIR="$tmp/root" PREFIX=/usr >"$tmp/inst" 2>&1 ||
    bad "make install: $(head -c 300 "$tmp/inst")"
lib="$tmp/root/usr/lib"
[ -f "$lib/libridefrf.so.$v" ] && [ -f "$lib/libridefrf.a" ] && ok || bad "installed libraries"
[ "$(readlink "$lib/libridefrf.so.$major")" = "libridefrf.so.$v" ] &&
    [ "$(readlink "$lib/libridefrf.so")" = "libridefrf.so.$major" ] && ok || bad "installed links"
[ -f "$tmp/root/usr/include/ridefrf/ridefrf.h" ] && ok || bad "installed umbrella header"
grep -qx "Version: $v" "$lib/pkgconfig/ridefrf.pc" && ok || bad "ridefrf.pc version"
summary

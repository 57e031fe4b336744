#!/bin/sh
# The library's layers, lowest first: a module may include the public header
# of a module in its own layer or below, never above. Checked over src/LAYER/*.c
# and include/ridefrf/*.h (a header belongs to the layer of its module).
# Prints each violation and ends with "N passed, M failed" (one check per file).
cd "$(dirname "$0")/.." || exit 1
order="core vehicle engine ride rig measure diagnose"
rank() { i=0; for l in $order; do [ "$l" = "$1" ] && { echo $i; return; }; i=$((i + 1)); done; echo 99; }
layer_of() {   # module name -> layer folder holding src/LAYER/module.c
    [ "$1" = cplx ] && { echo core; return; }   # rf_complex: a type, no module
    for l in $order; do [ -f "src/$l/$1.c" ] && { echo "$l"; return; }; done; echo "?"
}
p=0; f=0
for file in src/*/*.c include/ridefrf/*.h; do
    case "$file" in
        src/cli/*) continue ;;
        src/*) own=$(echo "$file" | cut -d/ -f2) ;;
        *) m=$(basename "$file" .h); own=$(layer_of "$m")
           [ "$m" = ridefrf ] && continue ;;
    esac
    ok=1
    for inc in $(sed -n 's/^#include "ridefrf\/\([a-z_]*\)\.h".*/\1/p' "$file"); do
        l=$(layer_of "$inc")
        if [ "$l" = "?" ] || [ "$(rank "$l")" -gt "$(rank "$own")" ]; then
            echo "$file ($own) includes ridefrf/$inc.h ($l)"; ok=0
        fi
    done
    if [ $ok -eq 1 ]; then p=$((p + 1)); else f=$((f + 1)); fi
done
echo "$p passed, $f failed"
[ $f -eq 0 ]

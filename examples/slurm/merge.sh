#!/bin/sh
# Concatenate the shards of a study or a diagnosis batch in order (the result
# equals the unsharded `ridefrf sweep` or `ridefrf diagnose --batch` output
# byte for byte). Usage: merge.sh N [DIR [EXT]]: DIR/00001.EXT ... DIR/N.EXT
# (default shards/, dat; diagnose.sbatch writes diag).
n=${1:?usage: merge.sh N [DIR [EXT]]}
dir=${2:-shards}
ext=${3:-dat}
i=1
while [ "$i" -le "$n" ]; do
    f="$dir/$(printf '%05d' "$i").$ext"
    [ -f "$f" ] || { echo "merge.sh: missing $f" >&2; exit 2; }
    cat "$f"
    i=$((i + 1))
done

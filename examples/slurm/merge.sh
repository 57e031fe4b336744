#!/bin/sh
# Concatenate the shards of a study in order (the result equals the unsharded
# `ridefrf sweep` output byte for byte). Usage: merge.sh N [DIR]
n=${1:?usage: merge.sh N [DIR]}
dir=${2:-shards}
i=1
while [ "$i" -le "$n" ]; do
    f="$dir/$(printf '%05d' "$i").dat"
    [ -f "$f" ] || { echo "merge.sh: missing $f" >&2; exit 2; }
    cat "$f"
    i=$((i + 1))
done

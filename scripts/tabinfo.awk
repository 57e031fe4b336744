# Reads a ridefrf table and prints what a gnuplot script needs to label it.
# Called from the scripts in this directory through gnuplot's system():
#   awk -v what=cols   -f tabinfo.awk FILE   column names (the last '#' line
#                                            before the first data row)
#   awk -v what=titles -f tabinfo.awk FILE   one double-quoted title per block
#                                            (the '#' line before each block's
#                                            column line: '# KEY = value'),
#                                            numbers shortened to 4 digits,
#                                            each 'KEY = number' followed by
#                                            KEY's unit from '# key units:'
#                                            (none for unit 1)
#   awk -v what=diag   -f tabinfo.awk FILE   diagnose --table: 'output amp'
#                                            per block, from '# index N: ...'
#   awk -v what=fpdiag -f tabinfo.awk FILE   the same with the block's input
#                                            (four-poster): 'output amp input'
#   awk -v what=meta -v key=model -f ...     the text after '# model: ';
#                                            with -v wrap=N folded at spaces
#                                            into lines of at most N characters
#   awk -v what=overrides -f tabinfo.awk F  the '# override: k=v' values, joined
#                                            by ', '
#   awk -v what=unit -v col=zs_mag -f ...    that column's unit from '# units:'
#                                            (m/s^2 written m/s²)
#   awk -v what=modeshare -v col=acc_wk_psd -f ...   comfort --psd: per
#                                            '# mode N: fn_hz F zeta Z dominant D'
#                                            line with F inside the table's range
#                                            (zeta < 1), 'N F D SHARE': the share
#                                            of the column's integral over f (the
#                                            RMS²) nearest that mode on a log axis
# Works on one file; prints nothing for what it does not find.

function short(s,    out, n) {
    # every decimal number in s to 4 significant digits
    out = ""
    while (match(s, /-?[0-9]+(\.[0-9]+)?([eE][-+]?[0-9]+)?/)) {
        n = substr(s, RSTART, RLENGTH)
        out = out substr(s, 1, RSTART - 1) sprintf("%.4g", n + 0)
        s = substr(s, RSTART + RLENGTH)
    }
    return out s
}
function withunits(s,    out, m, eq, k) {
    # "cs = 339.4" -> "cs = 339.4 N s/m" for the keys of '# key units:'
    out = ""
    while (match(s, /[A-Za-z_][A-Za-z_0-9]* = -?[0-9]+(\.[0-9]+)?([eE][-+]?[0-9]+)?/)) {
        m = substr(s, RSTART, RLENGTH)
        eq = index(m, " = ")
        k = substr(m, 1, eq - 1)
        out = out substr(s, 1, RSTART - 1) m ((k in kunit) && kunit[k] != "1" ? " " kunit[k] : "")
        s = substr(s, RSTART + RLENGTH)
    }
    return out s
}
function fold(s, n,    out, line, w, i, nw) {
    # s in lines of at most n characters, broken at spaces
    nw = split(s, w, " ")
    out = ""; line = ""
    for (i = 1; i <= nw; i++) {
        if (line != "" && length(line) + 1 + length(w[i]) > n) { out = out line "\n"; line = w[i] }
        else line = line (line == "" ? "" : " ") w[i]
    }
    return out line
}
function pretty(u) {
    gsub(/\^2/, "²", u)
    return u
}
BEGIN { ncom = 0; indata = 0; done_cols = 0 }
/^# mode [0-9]+: fn_hz / {
    if ($8 + 0 < 1) { nmode++; mnum[nmode] = $3; sub(/:$/, "", mnum[nmode]); mfn[nmode] = $5 + 0; mdom[nmode] = $9 }
}
/^#/ {
    line = $0
    sub(/^# ?/, "", line)
    if (indata) { ncom = 0; indata = 0 }
    com[++ncom] = line
    if (what == "meta" && index(line, key ": ") == 1 && !done_meta) {
        txt = substr(line, length(key) + 3)
        print (wrap > 0 ? fold(txt, wrap) : txt); done_meta = 1
    }
    if (index(line, "key units: ") == 1) {
        n = split(substr(line, 12), parts, /; */)
        for (i = 1; i <= n; i++) {
            sp = index(parts[i], " ")
            if (sp > 1) kunit[substr(parts[i], 1, sp - 1)] = pretty(substr(parts[i], sp + 1))
        }
    }
    if (what == "overrides" && index(line, "override: ") == 1)
        ov = ov (ov == "" ? "" : ", ") substr(line, 11)
    if (what == "unit" && index(line, "units: ") == 1 && !done_unit) {
        n = split(substr(line, 8), parts, /; */)
        for (i = 1; i <= n; i++) {
            # "NAME UNIT" or "NAME1, NAME2 UNIT"; "*_phase_deg deg" is a wildcard
            m = split(parts[i], tok, " ")
            for (j = 1; j < m && tok[j] ~ /,$/; j++) ;
            u = tok[j + 1]
            for (k = j + 2; k <= m; k++) u = u " " tok[k]
            for (k = 1; k <= j; k++) {
                nm = tok[k]; sub(/,$/, "", nm)
                if (nm == col && !done_unit) { print pretty(u); done_unit = 1 }
                if (nm ~ /^\*_/ && length(col) > length(nm) - 1 &&
                    substr(col, length(col) - length(nm) + 2) == substr(nm, 2)) wild = u
            }
        }
        if (!done_unit && wild != "") { print pretty(wild); done_unit = 1 }
    }
    next
}
NF == 0 { next }
{
    if (what == "modeshare") {
        if (!scol) { nc = split(com[ncom], cn, " "); for (i = 1; i <= nc; i++) if (cn[i] == col) scol = i }
        if (scol) {
            f = $1 + 0; g = $scol + 0
            if (nrow++) {
                # the interval's RMS² goes to the mode nearest its midpoint (log f)
                fm = sqrt(f * fprev); best = 0
                for (i = 1; i <= nmode; i++)
                    if (!best || (log(fm / mfn[i]))^2 < (log(fm / mfn[best]))^2) best = i
                part[best] += 0.5 * (g + gprev) * (f - fprev); total += 0.5 * (g + gprev) * (f - fprev)
            } else flo = f
            fprev = f; gprev = g; fhi = f
        }
    }
    if (!indata) {
        indata = 1
        if (what == "cols" && !done_cols) { print com[ncom]; done_cols = 1 }
        t = (ncom >= 2) ? com[ncom - 1] : ""
        if (what == "titles") printf "\"%s\" ", withunits(short(t))
        if ((what == "diag" || what == "fpdiag") && match(t, /^index [0-9]+: output /)) {
            rest = substr(t, RLENGTH + 1)
            sub(/, road_amp_m /, " ", rest)
            # four-poster tables name the block's input: kept by fpdiag only
            if (what == "fpdiag") { if (!sub(/, input /, " ", rest)) rest = rest " -" }
            else sub(/, input .*/, "", rest)
            printf "%s ", rest
        }
    }
}
END {
    if (what == "modeshare" && total > 0)
        for (i = 1; i <= nmode; i++)
            if (mfn[i] >= flo && mfn[i] <= fhi) printf "%s %.6g %s %.6g\n", mnum[i], mfn[i], mdom[i], part[i] / total
    if (what == "overrides" && ov != "") print ov
    if (what == "titles" || what == "diag" || what == "fpdiag") printf "\n" }

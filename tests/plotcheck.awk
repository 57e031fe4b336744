# Reads the SVG rendering of a plot (scripts/term.gp, svg=1) and prints one
# "FAIL ..." line per defect an engineer would see in the PNG, nothing when
# it reads well:
#   - a text (title, label, legend entry, tick label) that runs off the
#     image (width estimated as CW x font size per character, a little less
#     than the 0.69 measured for Sans, so only real overruns count);
#   - a panel without y tick labels; an axis (tick labels along one border
#     of one panel) with fewer than MINT or more than MAXT labels, or labels
#     that overlap their neighbours;
#   - a y or y2 axis without a rotated label beside it, an x axis without a
#     label below it (unless another x axis of the same column is below:
#     stacked panels share it), an x2 axis without one above;
#   - no title above the axes;
#   - a string of the file EXPECT (one per line) that is no text's part.
#     awk -v expect=FILE -f tests/plotcheck.awk PLOT.svg
# gnuplot's SVG writes a tick as a <path d='... M x,y L x,y'/> ending on the
# line of its label's <g transform="translate(x,y)">; other texts have none.
# An axis whose labels are names, or the whole numbers 1, 2, ... (categories
# such as mode numbers), may have fewer than MINT labels.
BEGIN { CW = 0.6; MINT = 3; MAXT = 15; W = 0; H = 0; nt = 0; nax = 0; pending = ""; npl = 0 }
function unesc(s) {
    gsub(/&lt;/, "<", s); gsub(/&gt;/, ">", s); gsub(/&quot;/, "\"", s)
    gsub(/&apos;/, "'", s); gsub(/&amp;/, "\\&", s)
    return s
}
# length in characters (UTF-8 continuation bytes not counted)
function clen(s,    t) { t = s; gsub(/[\200-\277]/, "", t); return length(t) }
function attr(line, name,    i, r) {
    i = index(line, name "=\"")
    if (!i) return ""
    r = substr(line, i + length(name) + 2)
    return substr(r, 1, index(r, "\"") - 1)
}
/viewBox=/ {
    split(attr($0, "viewBox"), vb, " ")
    W = vb[3] + 0; H = vb[4] + 0
}
/<g transform="translate\(/ {
    g = $0
    tr = substr(g, index(g, "translate(") + 10)
    tr = substr(tr, 1, index(tr, ")") - 1)
    split(tr, xy, ",")
    gx = xy[1] + 0; gy = xy[2] + 0
    grot = index(g, "rotate(") > 0
    ganchor = attr(g, "text-anchor"); gfs = attr(g, "font-size") + 0
    gtick = ""
    # a tick path ending on the same line: of its segments there (minor
    # ticks and the mirrored tick share the path) the one nearest the label
    best = -1; rest = g
    if (index(g, "'/>") && index(g, "<path")) rest = substr(g, 1, index(g, "'/>"))
    while (match(rest, /M[-0-9.]+,[-0-9.]+ L[-0-9.]+,[-0-9.]+/)) {
        seg = substr(rest, RSTART + 1, RLENGTH - 1); rest = substr(rest, RSTART + RLENGTH)
        split(seg, pq, / L/); split(pq[1], q1, ",")
        d = abs(q1[1] - gx) + abs(q1[2] - gy)
        if (best < 0 || d < best) { best = d; bseg = seg }
    }
    if (best >= 0) {
        split(bseg, pq, / L/); split(pq[1], p1, ","); split(pq[2], p2, ",")
        # (a tick is short: an arrow or a line sample is no tick)
        if (abs(p1[1] - p2[1]) + abs(p1[2] - p2[2]) > 0.025 * W) gtick = ""
        else if (p1[2] + 0 == p2[2] + 0) gtick = (gx < p1[1] + 0 ? "y" : "y2") SUBSEP (p1[1] + 0)
        else if (p1[1] + 0 == p2[1] + 0) gtick = (gy > p1[2] + 0 ? "x" : "x2") SUBSEP (p1[2] + 0)
    }
    pending = "g"
    next
}
pending == "g" && /<text[ >]/ {
    s = $0
    sub(/^[ \t]*<text[^>]*>/, "", s); sub(/<\/text>.*$/, "", s)
    s = unesc(s)
    pending = ""
    if (s ~ /^[ \t]*$/) next
    nt++
    tx[nt] = gx; ty[nt] = gy; trot[nt] = grot; tanc[nt] = ganchor; tfs[nt] = gfs
    ttext[nt] = s; ttick[nt] = gtick
    if (gtick != "") {
        # the labels of one border of one panel are one axis; gnuplot draws
        # a panel's axes before its plots, so a tick belongs to the panel
        # after the plots seen so far
        panel = npl + 1
        key = panel SUBSEP gtick
        if (kind_of(gtick) ~ /^y/) yaxis[panel] = 1
        if (!(key in axid)) { nax++; axid[key] = nax; axkey[nax] = gtick; axn[nax] = 0 }
        a = axid[key]
        axn[a]++; axt[a, axn[a]] = nt
    }
    next
}
# plot groups are gnuplot_plot_<n><panel letter>: a new letter, a new panel
/<g id="gnuplot_plot_[0-9]+[a-z]*"/ {
    id = $0; sub(/.*<g id="gnuplot_plot_[0-9]+/, "", id); sub(/".*/, "", id)
    if (!(id in seenpl)) { seenpl[id] = 1; npl++ }
}
{ pending = "" }
function extent(i,    w) {
    w = clen(ttext[i]) * CW * tfs[i]
    if (tanc[i] == "end") { lo = -w; hi = 0 } else if (tanc[i] == "middle") { lo = -w / 2; hi = w / 2 } else { lo = 0; hi = w }
}
END {
    if (W <= 0 || H <= 0) { print "FAIL no SVG viewBox (not a gnuplot SVG?)"; exit }
    if (nt == 0) { print "FAIL no text at all"; exit }
    top = H
    for (i = 1; i <= nt; i++) {
        extent(i)
        if (trot[i]) { if (ty[i] - hi < 0 || ty[i] - lo > H || tx[i] - tfs[i] < 0 || tx[i] > W)
                           printf "FAIL text runs off the image: '%s' (rotated, at %g,%g; image %gx%g)\n", ttext[i], tx[i], ty[i], W, H }
        else if (tx[i] + lo < 0 || tx[i] + hi > W || ty[i] - tfs[i] < 0 || ty[i] > H)
            printf "FAIL text runs off the image: '%s' (%d characters at %g,%g; image %gx%g)\n", ttext[i], clen(ttext[i]), tx[i], ty[i], W, H
        if (ttick[i] != "" && ty[i] < top) top = ty[i]
    }
    # every panel has a y axis with tick labels
    for (p = 1; p <= npl; p++) if (!(p in yaxis)) printf "FAIL panel %d of %d: no y axis tick labels\n", p, npl
    # a title: some horizontal text above every tick label
    ok = 0
    for (i = 1; i <= nt; i++) if (ttick[i] == "" && !trot[i] && ty[i] < top) ok = 1
    if (!ok) print "FAIL no title above the axes"
    for (a = 1; a <= nax; a++) {
        split(axkey[a], k, SUBSEP); kind = k[1]; border = k[2] + 0
        n = axn[a]
        lo_x = 1e9; hi_x = -1e9; lo_y = 1e9; hi_y = -1e9; names = ""
        for (j = 1; j <= n; j++) {
            i = axt[a, j]; names = names (j > 1 ? " " : "") ttext[i]
            if (tx[i] < lo_x) lo_x = tx[i]; if (tx[i] > hi_x) hi_x = tx[i]
            if (ty[i] < lo_y) lo_y = ty[i]; if (ty[i] > hi_y) hi_y = ty[i]
        }
        where = sprintf("%s axis at %g (labels %s)", kind, border, names)
        if (length(where) > 160) where = substr(where, 1, 157) "..."
        cat = 1
        for (j = 1; j <= n; j++) { v = ttext[axt[a, j]]; gsub(/ /, "", v); if (v ~ /^[-+0-9.eE]+$/ && v != j "") cat = 0 }
        if ((n < MINT && !cat) || n > MAXT) printf "FAIL %s: %d tick labels (want %d to %d)\n", where, n, MINT, MAXT
        # neighbours apart: y by a line height, x by half their widths
        for (j = 1; j <= n; j++) for (m = j + 1; m <= n; m++) {
            i = axt[a, j]; q = axt[a, m]
            if (kind ~ /^y/) { if (abs(ty[i] - ty[q]) < 0.9 * tfs[i]) { printf "FAIL %s: labels '%s' and '%s' overlap\n", where, ttext[i], ttext[q]; j = n; break } }
            else if (abs(tx[i] - tx[q]) < (clen(ttext[i]) + clen(ttext[q])) / 2 * CW * tfs[i] + 0.3 * tfs[i]) {
                printf "FAIL %s: labels '%s' and '%s' overlap\n", where, ttext[i], ttext[q]; j = n; break }
        }
        # the axis label
        ok = 0
        for (i = 1; i <= nt; i++) {
            if (ttick[i] != "") continue
            extent(i)
            if (kind == "y" && trot[i] && tx[i] < lo_x && ty[i] - hi < hi_y && ty[i] - lo > lo_y) ok = 1
            if (kind == "y2" && trot[i] && tx[i] > hi_x && ty[i] - hi < hi_y && ty[i] - lo > lo_y) ok = 1
            if (kind == "x" && !trot[i] && ty[i] > hi_y && ty[i] < hi_y + 4 * tfs[i] && tx[i] + lo < hi_x && tx[i] + hi > lo_x) ok = 1
            if (kind == "x2" && !trot[i] && ty[i] < lo_y && ty[i] > lo_y - 4 * tfs[i] && tx[i] + lo < hi_x && tx[i] + hi > lo_x) ok = 1
        }
        if (kind == "x" && !ok)   # stacked panels: an x axis of the same column further down
            for (b = 1; b <= nax; b++) {
                split(axkey[b], kb, SUBSEP)
                if (kb[1] == "x" && kb[2] + 0 > border && tx[axt[b, 1]] >= lo_x - 50 && tx[axt[b, 1]] <= hi_x + 50) ok = 1
            }
        if (!ok) printf "FAIL %s: no axis label\n", where
    }
    if (expect != "") {
        while ((getline e < expect) > 0) {
            if (e == "") continue
            ok = 0
            for (i = 1; i <= nt; i++) if (index(ttext[i], e)) { ok = 1; break }
            if (!ok) printf "FAIL expected text '%s' not in the plot\n", e
        }
        close(expect)
    }
}
function abs(v) { return v < 0 ? -v : v }
function kind_of(key,    k) { split(key, k, SUBSEP); return k[1] }

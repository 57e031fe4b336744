# The terminal of every script here, loaded after it sets pw, ph (PNG size,
# pixels) and fs (font size, points): pngcairo into `out`, or with svg=1
# the same figure as SVG (tests/plots.sh reads its text: every title, label,
# legend entry and tick label with its position; pixels = SVG units).
if (exists("svg") && svg) {
    set terminal svg noenhanced size pw, ph font sprintf("Sans,%d", fs)
} else {
    set terminal pngcairo noenhanced size pw, ph font sprintf("Sans,%d", fs)
}
set output out

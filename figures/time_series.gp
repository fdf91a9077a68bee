# One curve per block of `data` (time, value), labelled with the block's compacity.
# The figure script sets ylabel and title_text.
set title title_text
set xlabel 'time t (s)'
compacities = system("grep '^# block' '".data."' | sed -E 's/.*C = ([0-9.]+).*/\\1/'")
blocks = words(compacities)
set key outside right top noopaque title 'C'
plot for [k=0:blocks-1] data index k using 1:2 with lines lt k+1 title sprintf('%.3f', word(compacities, k+1) + 0)

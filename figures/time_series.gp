# One curve per block of `data` (time, value: with several runs per point their mean),
# labelled with the block's compacity.
# The figure script sets ylabel and title_text.
if (runs_per_point + 0 > 1) title_text = title_text.sprintf(' (each curve the mean of %s runs)', runs_per_point)
set title title_text
set xlabel 'time t (s)'
compacities = system("grep '^# block' '".data."' | sed -E 's/.*C = ([0-9.]+).*/\\1/'")
blocks = words(compacities)
set key outside right top noopaque title 'C'
# Each control's highest compacity, faint and dashed, beside the data's.
plot for [k=0:blocks-1] data index k using 1:2 with lines lt k+1 title sprintf('%.3f', word(compacities, k+1) + 0), \
     for [k=1:words(control_files)] word(control_files, k) index (blocks - 1) using 1:2 with lines \
         lc rgb control_colour lw 2 dt 2 title sprintf('%.3f, control: %s', word(compacities, blocks) + 0, word(control_names, k)) noenhanced

# Shared style of every figure. The pipeline (granseg-figure) sets: dir (this folder), data
# (the figure's table), extra (its .fits or .summary.dat), out, term (png or pdf), stamp, and
# control_names, control_files (the controls' tables, space-separated; empty when none is made).
if (term eq 'pdf') {
  set terminal pdfcairo enhanced size 7in,4.5in font 'Helvetica,10'
} else {
  set terminal pngcairo enhanced size 1400,900 font 'Helvetica,13'
}
set output out
set encoding utf8
set border lw 1.2
set tics nomirror out
set key top left box opaque
# Runs averaged per point, from the table's header (1 for tables written before it said so).
runs_per_point = system("sed -n 's/.*; runs per point \\([0-9]*\\);.*/\\1/p' '".data."' | head -1")
if (strlen(runs_per_point) == 0) runs_per_point = '1'
# Provenance in a corner: figure, profile, git commit, number of runs.
set label 999 stamp at screen 0.995, 0.008 right font ',8' tc rgb 'gray40' front
if (!exists("control_files")) control_files = ''
if (!exists("control_names")) control_names = ''
# Controls (the mechanism removed) are drawn faint, open symbols, in this colour.
control_colour = '#a6acaf'
# c's bronze, p's black (the captions colour the p's black).
c_colour = 0xb87333
p_colour = 0x000000
set linetype 1 lc rgb '#1b4f72' lw 2 pt 7 ps 1.2
set linetype 2 lc rgb '#b03a2e' lw 2 pt 5 ps 1.2
set linetype 3 lc rgb '#1e8449' lw 2 pt 9 ps 1.2
set linetype 4 lc rgb '#7d3c98' lw 2 pt 11 ps 1.2
set linetype 5 lc rgb '#b9770e' lw 2 pt 13 ps 1.2
set linetype 6 lc rgb '#117a65' lw 2 pt 15 ps 1.2
set linetype 7 lc rgb '#566573' lw 2 pt 4 ps 1.2
set linetype 8 lc rgb '#cb4335' lw 2 pt 6 ps 1.2

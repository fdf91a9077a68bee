# Shared style of every figure. The pipeline (granseg-figure) sets: dir (this folder), data
# (the figure's table), extra (its .fits or .summary.dat), out, term (png or pdf), stamp,
# profile_note (the profile and its sizes), and control_names, control_files (the controls'
# tables, space-separated; empty when none is made).
# Fonts readable at half size on a slide: 16 px on the 1400 px PNG, 12 pt on the 7 in PDF.
if (term eq 'pdf') {
  set terminal pdfcairo enhanced size 7in,4.5in font 'Helvetica,12'
} else {
  set terminal pngcairo enhanced size 1400,900 font 'Helvetica,16'
}
set output out
set encoding utf8
set border lw 1.2
set tics nomirror out
set key top left box opaque
# Runs averaged per point, from the table's header (1 for tables written before it said so).
runs_per_point = system("sed -n 's/.*; runs per point \\([0-9]*\\);.*/\\1/p' '".data."' | head -1")
if (strlen(runs_per_point) == 0) runs_per_point = '1'
# Provenance in a corner: figure, profile, git commit, number of runs; and, top left, which
# profile (and tray) made the figure, so that a quick figure is not taken for the paper's.
set label 999 stamp at screen 0.995, 0.008 right font ',10' tc rgb 'gray40' front
if (!exists("profile_note")) profile_note = ''
set label 998 profile_note at screen 0.005, 0.985 left font ',12' tc rgb '#555555' front noenhanced
if (!exists("control_files")) control_files = ''
if (!exists("control_names")) control_names = ''
# Controls (the mechanism removed) are drawn faint, open symbols, in this colour.
control_colour = '#a6acaf'
# c's bronze, p's black (the captions colour the p's black).
c_colour = 0xb87333
p_colour = 0x000000
# Okabe & Ito's colour-blind-safe palette, each colour with a dash pattern and symbol of its own,
# so that curves stay apart in grey and for every kind of colour vision.
set linetype 1 lc rgb '#0072B2' lw 2.5 dt 1 pt 7 ps 1.3
set linetype 2 lc rgb '#D55E00' lw 2.5 dt 2 pt 5 ps 1.3
set linetype 3 lc rgb '#009E73' lw 2.5 dt 3 pt 9 ps 1.3
set linetype 4 lc rgb '#CC79A7' lw 2.5 dt 4 pt 11 ps 1.3
set linetype 5 lc rgb '#E69F00' lw 2.5 dt 5 pt 13 ps 1.3
set linetype 6 lc rgb '#56B4E9' lw 2.5 dt (12,4,2,4,2,4) pt 15 ps 1.3
set linetype 7 lc rgb '#000000' lw 2.5 dt (2,6) pt 4 ps 1.3
set linetype 8 lc rgb '#999933' lw 2.5 dt (16,6) pt 6 ps 1.3

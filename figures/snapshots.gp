# Snapshot panels drawn to scale: each block of `data` is one panel (x, y, radius in m;
# species), drawn in mm. The figure script sets rows, cols and panel_title(k) (and panels, where
# a domain panel takes the last cell).
# Each panel spans the tray and no more (the box from the table); the canvas is as tall as the
# panels' rows need, so that no gutter is left beside them.
box_x = system("sed -n 's/^# box_length_x_m = //p' '".data."' | head -1") * 1e3
box_y = system("sed -n 's/^# box_length_y_m = //p' '".data."' | head -1") * 1e3
left = 0.07; right = 0.99; bottom_px = 80.0; top_px = 90.0; row_gap_px = 80.0
# A domain panel's y label needs room beside the snapshot on its left.
col_gap = exists("domain_panel") ? 0.08 : 0.05
panel_w_px = 1400 * (right - left - (cols - 1) * col_gap) / cols
canvas_px = rows * panel_w_px * box_y / box_x + (rows - 1) * row_gap_px + bottom_px + top_px
if (term eq 'pdf') {
  canvas_in = 7.0 * canvas_px / 1400
  set terminal pdfcairo enhanced size 7, canvas_in font 'Helvetica,12'
} else {
  set terminal pngcairo enhanced size 1400, int(canvas_px) font 'Helvetica,16'
}
set output out
set multiplot layout rows, cols title title_text \
    margins left, right, bottom_px / canvas_px, 1 - top_px / canvas_px spacing col_gap, row_gap_px / canvas_px
# The colour key: the c's bronze, the p's black.
# The colour key under the profile note, clear of the title.
set label 996 "{/:Bold \342\227\217} c (bronze spheres)" at screen 0.005, 1 - 48 / canvas_px left tc rgb c_colour font ',14'
set label 995 "{/:Bold \342\227\217} p (poppy seeds)" at screen 0.16, 1 - 48 / canvas_px left tc rgb p_colour font ',14'
set label 998 at screen 0.005, 1 - 20 / canvas_px
set size ratio -1
unset key
panel_count = exists("panels") ? panels : rows*cols
do for [k=0:panel_count-1] {
  set xrange [0:box_x]
  set yrange [0:box_y]
  set title panel_title(k) font ',15' offset 0, -0.5
  # Axis labels on the outer panels only: the bottom row's x, the left column's y.
  if (int(k / cols) == rows - 1) { set xlabel 'x (mm)' offset 0, 0.5 } else { unset xlabel }
  if (k % cols == 0) { set ylabel 'y (mm)' offset 1, 0 } else { unset ylabel }
  plot data index k using ($1*1e3):($2*1e3):($3*1e3):($4 == 1 ? p_colour : c_colour) \
       with circles fill solid noborder lc rgb variable
}
if (exists("domain_panel")) { load dir.'domains_panel.gp' }
unset multiplot

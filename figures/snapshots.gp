# Snapshot panels drawn to scale: each block of `data` is one panel (x, y, radius in m;
# species), drawn in mm. The figure script sets rows, cols and panel_title(k).
set multiplot layout rows, cols title title_text
set size ratio -1
unset key
set xlabel 'x (mm)' offset 0, 0.5
set ylabel 'y (mm)' offset 1, 0
panel_count = exists("panels") ? panels : rows*cols
do for [k=0:panel_count-1] {
  set title panel_title(k) font ',10'
  plot data index k using ($1*1e3):($2*1e3):($3*1e3):($4 == 1 ? p_colour : c_colour) \
       with circles fill solid noborder lc rgb variable
}
if (exists("domain_panel")) { load dir.'domains_panel.gp' }
unset multiplot

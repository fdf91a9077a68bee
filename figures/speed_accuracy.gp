# Speed against accuracy (bench_speed_accuracy's table, docs/performance.md): each observable's
# error relative to its knob's finest setting (phases: difference in rad) against the cost in CPU
# seconds per simulated second, one curve per knob. Circles: the paper's setting; squares: every
# observable within two standard errors of the finest (the c's drive response, 6 microns, not
# judged). granseg's pipeline conventions: dir, data, out, term, stamp.
load dir.'style.gp'
set multiplot layout 3, 2 title 'Speed against accuracy: standard scene, 1/16 tray, C = 0.6043' font ',13'
set logscale x
set xlabel 'CPU s per simulated s'
set key top right font ',8' box opaque
knob_title(k) = word('"t_{minupdate} (exact)" "t_{minupdate} (first order)" "t_{minupdate}, no noise" "t_{icolmin}" "per-species interval (off, on)" "tray area"', k + 1)
stats data using 1 nooutput
blocks = STATS_blocks
do for [p=0:5] {
  col = word('34 30 42 40 48 50', p + 1) + 0
  if (p > 0) { unset key }
  set ylabel word('"T_{p,x} rel. error" "T_{c,x} rel. error" "pp collisions rel. error" "cp collisions rel. error" "p drive amplitude rel. error" "p drive phase error (rad)"', p + 1)
  set arrow 1 from graph 0, first 0 to graph 1, first 0 nohead lc rgb 'gray60' dt 2
  plot for [k=0:blocks-1] data index k using 5:col:(column(col+1)) with yerrorlines lt k+1 ps 0.8 title (p == 0 ? knob_title(k) : ''), \
       for [k=0:blocks-1] data index k using 5:($2 == 1 ? column(col) : 1/0) with points lt k+1 pt 6 ps 2.5 notitle, \
       for [k=0:blocks-1] data index k using 5:($7 == 1 ? column(col) : 1/0) with points lc rgb 'gray30' pt 4 ps 1.8 notitle
}
unset multiplot

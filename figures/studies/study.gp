# A sensitivity study: the segregation index of each reading (one column of points per series,
# each point one scanned value, labelled with it), the mixed start at 0, every c in one
# close-packed cluster at 1, and the claims' "segregated" threshold. The study's script sets
# title_text and series_title(k), and loads style.gp first.
# The index sits in columns 11-12 of a saturation table with two runs per point (x, late,
# late_error, start, start_error, one_cluster, fits_failed, unsaturated, late_1, late_2,
# segregation_index, segregation_index_error); the check below refuses any other layout.
columns = system("grep -m1 '^# x late' '".data."'")
if (strstrt(columns, 'late_2 segregation_index segregation_index_error') == 0) {
  print 'study.gp: '.data.' is not a two-runs-per-point saturation table'
  exit status 1
}
set title title_text
stats data using 1 nooutput
blocks = STATS_blocks
threshold = system("sed -n 's/^segregation_index = \\([0-9.]*\\).*/\\1/p' '".dir."../paper_params/claims.toml' | head -1")
set xrange [-0.6:blocks-0.4]
set xtics () rotate by -25 font ',10' scale 0
do for [k=0:blocks-1] { set xtics add (series_title(k) k) }
set ylabel 'segregation index (0: mixed start, 1: one c cluster)'
set yrange [-0.1:*]
unset key
set bmargin 7
set arrow 1 from graph 0, first threshold to graph 1, first threshold nohead dt 2 lc rgb 'gray30'
set label 1 sprintf('segregated (claims.toml): index >= %s', threshold) at graph 0.01, first threshold offset 0,0.6 font ',9' tc rgb 'gray30'
set arrow 2 from graph 0, first 0 to graph 1, first 0 nohead lc rgb 'gray70'
plot for [k=0:blocks-1] data index k using (k + 0.22*($0 - 0.5)):11:12 with yerrorbars lt (k % 8) + 1 notitle, \
     for [k=0:blocks-1] data index k using (k + 0.22*($0 - 0.5)):11:(sprintf('%.3g', $1)) with labels offset 0,-1.2 font ',8' tc rgb 'gray30' notitle

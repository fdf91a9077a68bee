# A panel after the snapshots: domain measures against time from the .summary.dat (`extra`),
# whose `domains` blocks hold per stored frame: 1 time_s, 2 available_area, 3 mean_cluster_size,
# 4 largest_fraction, 5 groups, 6 wall_attached_fraction, 7 wall_density_x, 8 wall_density_y,
# 9 anisotropy, 10 length_x_m, 11 length_y_m. The figure script sets domain_panel: 'anisotropy'
# (one curve per run shown, Fig. 2) or 'walls' (x and y wall-strip densities of one run).
domain_blocks = system("grep '^# block' '".extra."' | grep -n 'domain measures' | cut -d: -f1")
# The controls' summaries (beside their tables), drawn faint: the same measure with the mechanism
# removed. Their domain blocks are numbered as the figure's.
control_summary(k) = substr(word(control_files, k), 1, strlen(word(control_files, k)) - 4).'.summary.dat'
control_blocks(k) = system("grep '^# block' '".control_summary(k)."' | grep -n 'domain measures' | cut -d: -f1")
set size noratio
set autoscale x
set xrange [0:*]
set xlabel 'time t (s)' offset 0, 0.5
set key top right font ',12' opaque
unset object
if (domain_panel eq 'anisotropy') {
  set title 'domain anisotropy L_y / L_x (stripes across the driving: >= 2)' font ',14' offset 0, -0.5
  set ylabel 'L_y / L_x' offset 1, 0
  set logscale y
  set yrange [0.3:30]
  domain_titles = system("grep '^# block' '".extra."' | grep 'domain measures' | sed -E 's/.*C = ([0-9.]+).*/\\1/'")
  plot for [c=1:words(control_files)] for [k=1:words(control_blocks(c))] control_summary(c) \
           index (word(control_blocks(c), k) - 1) using 1:(column(9) > 0 ? column(9) : 1/0) with lines \
           lc rgb control_colour lw 1.5 dt 1 title (k == 1 ? 'control: '.word(control_names, c) : '') noenhanced, \
       for [k=1:words(domain_blocks)] extra index (word(domain_blocks, k) - 1) using 1:(column(9) > 0 ? column(9) : 1/0) \
       with lines lt k title sprintf('C = %.3f', word(domain_titles, k) + 0), \
       2 with lines dt 2 lc rgb 'gray40' notitle
  unset logscale y
}
if (domain_panel eq 'walls') {
  set title 'c density in the wall strips / the bulk''s (congregation: >= 2)' font ',14' offset 0, -0.5
  set ylabel 'strip density / bulk' offset 1, 0
  set yrange [0:*]
  # One run: its x and y walls; several (a scan of C): the y walls of each, by C.
  if (words(domain_blocks) == 1) {
    b = word(domain_blocks, 1) - 1
    plot for [c=1:words(control_files)] control_summary(c) index (word(control_blocks(c), 1) - 1) using 1:8 \
             with lines lc rgb control_colour lw 1.5 title 'y walls, control: '.word(control_names, c) noenhanced, \
         extra index b using 1:7 with lines lt 1 title 'x walls (end walls)', \
         extra index b using 1:8 with lines lt 2 title 'y walls', \
         2 with lines dt 2 lc rgb 'gray40' notitle
  } else {
    wall_titles = system("grep '^# block' '".extra."' | grep 'domain measures' | sed -E 's/.*C = ([0-9.]+).*/\\1/'")
    plot for [c=1:words(control_files)] for [k=1:words(control_blocks(c))] control_summary(c) \
             index (word(control_blocks(c), k) - 1) using 1:8 with lines lc rgb control_colour lw 1.5 \
             title (k == 1 ? 'y walls, control: '.word(control_names, c) : '') noenhanced, \
         for [k=1:words(domain_blocks)] extra index (word(domain_blocks, k) - 1) using 1:8 \
         with lines lt k title sprintf('y walls, C = %.3f', word(wall_titles, k) + 0), \
         2 with lines dt 2 lc rgb 'gray40' notitle
  }
}

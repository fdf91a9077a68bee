# A movie's frames: block k of `data` is stored frame k (x, y, radius in m; species), drawn in
# mm to scale as Fig. 1's panels, its time from `times` (one per line). granseg-figure sets dir,
# data, times, frames_dir, frame_count, width, height, box_x, box_y (mm), stamp.
set terminal pngcairo size width, height font 'Helvetica,12'
set size ratio -1
unset key
set border lw 1
set tics nomirror out
set xrange [0:box_x]
set yrange [0:box_y]
set xlabel 'x (mm)'
set ylabel 'y (mm)'
set label 999 stamp at screen 0.995, 0.01 right font ',8' tc rgb 'gray40' front
c_colour = 0xb87333
p_colour = 0x000000
do for [k=0:frame_count-1] {
  set output sprintf('%s/frame%06d.png', frames_dir, k)
  set title sprintf('t = %.2f s', real(system(sprintf("sed -n '%dp' '%s'", k + 1, times))))
  plot data index k using ($1*1e3):($2*1e3):($3*1e3):($4 == 1 ? p_colour : c_colour) \
       with circles fill solid noborder lc rgb variable
}

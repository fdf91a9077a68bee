# A movie's frames, drawn in mm to scale as Fig. 1's panels (c's bronze, p's black).
# granseg-figure sets dir, width, height, box_x, box_y (mm), stamp and part: a list of frames,
# each `FRAME = 'file'; TIME = t; OUTPUT = 'png'; @draw` (file: x, y, radius in m; species), so
# that each worker reads only its own frames' files.
set terminal pngcairo size width, height font 'Helvetica,14'
set size ratio -1
unset key
set border lw 1
set tics nomirror out
set xrange [0:box_x]
set yrange [0:box_y]
set xlabel 'x (mm)'
set ylabel 'y (mm)'
set label 999 stamp at screen 0.995, 0.01 right font ',9' tc rgb 'gray40' front
c_colour = 0xb87333
p_colour = 0x000000
draw = "set output OUTPUT; set title sprintf('t = %.2f s', TIME); " \
     . "plot FRAME using ($1*1e3):($2*1e3):($3*1e3):($4 == 1 ? p_colour : c_colour) " \
     . "with circles fill solid noborder lc rgb variable"
load part

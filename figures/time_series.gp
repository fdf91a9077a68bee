# One curve per block of `data` (time, value: with several runs per point their mean, each run
# in a column after it), labelled with the block's compacity; with several runs a band of one
# standard error of the mean (the runs' scatter) around each curve.
# The figure script sets ylabel, title_text and, for a length drawn in mm, yscale.
if (runs_per_point + 0 > 1) title_text = title_text.sprintf(' (each curve the mean of %s runs)', runs_per_point)
set title title_text
set xlabel 'time t (s)'
compacities = system("grep '^# block' '".data."' | sed -E 's/.*C = ([0-9.]+).*/\\1/'")
blocks = words(compacities)
set key outside right top noopaque title 'C' Left reverse
if (!exists("yscale")) yscale = 1
n_runs = runs_per_point + 0
# The standard error of the mean of the runs' columns 3 ... 2 + n_runs.
sem(dummy) = n_runs < 2 ? 0 : sqrt(sum [r=1:n_runs] (column(2 + r) - column(2)) ** 2 / (n_runs - 1) / n_runs)
# Drawn smoothed: an exponential moving average over smooth_time (a frame-to-frame jitter hides
# the trend in many curves), restarted at each block's first point; state i of ey/et per curve
# element, so the band's edges and the curve each keep their own.
smooth_time = 1.0  # s
array ey[3]; array et[3]
ema(i, t, y) = (column(0) == 0 ? (et[i] = t, ey[i] = y) : \
                (ey[i] = ey[i] + (1 - exp(-(t - et[i]) / smooth_time)) * (y - ey[i]), et[i] = t, ey[i]))
set label 997 sprintf('curves: moving average over %.1f s', smooth_time).(n_runs > 1 ? '; bands: one standard error of the mean of the runs' : '') \
    at graph 0.01, graph 0.97 left font ',12' tc rgb '#555555'
# Each control's highest compacity, faint and dashed, beside the data's.
plot for [k=0:blocks-1] data index k using 1:(ema(2, $1, yscale * ($2 - sem(0)))):(ema(3, $1, yscale * ($2 + sem(0)))) \
         with filledcurves lc k+1 fs transparent solid 0.18 noborder notitle, \
     for [k=0:blocks-1] data index k using 1:(ema(1, $1, yscale * $2)) with lines lt k+1 \
         title sprintf('%.3f', word(compacities, k+1) + 0), \
     for [k=1:words(control_files)] word(control_files, k) index (blocks - 1) using 1:(ema(1, $1, yscale * $2)) with lines \
         lc rgb control_colour lw 2 dt 2 title sprintf('%.3f, control: %s', word(compacities, blocks) + 0, word(control_names, k)) noenhanced

# Late-time values against the scanned parameter: block 0 the figure's series (mean, error bar
# from the runs), further blocks (if any) comparison series; the start (t = 0) of each point. The figure script sets xlabel,
# ylabel, title_text and series_title(k).
set title title_text
stats data using 1 nooutput
blocks = STATS_blocks
set key top left
plot for [k=0:blocks-1] data index k using 1:2:3 with yerrorbars lt k+1 ps 1.5 title series_title(k), \
     data index 0 using 1:2 with lines lt 1 dt 2 notitle, \
     data index 0 using 1:4 with points lt 7 pt 6 title 'start (mean of 1-3 s)', \
     for [k=1:words(control_files)] word(control_files, k) index 0 using 1:2:3 with yerrorbars \
         lc rgb control_colour pt 6 ps 1.2 title 'control: '.word(control_names, k) noenhanced

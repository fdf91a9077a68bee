# Fig. 8: positions of the Voronoi-histogram peaks (squares; leftmost and rightmost) and their
# full widths at 3/4 maximum (filled circles, where they exist) against compacity.
load dir.'style.gp'
set title 'Fig. 8: histogram peaks and 3/4-maximum widths'
set xlabel 'compacity C'
set ylabel 'density {/Symbol r} / width'
set key top left
# Columns: C rule peak_index position height width_3/4 width_status significance height_error; the paper's
# rule (rule 0) and peaks standing 3 standard errors out of the histogram.
sig(s) = s >= 3
plot data index 0 using 1:($2 == 0 && $3 == 0 && sig($8) ? $4 : 1/0) with linespoints lt 1 pt 5 title 'leftmost peak', \
     data index 0 using 1:($2 == 0 && $3 > 0 && sig($8) ? $4 : 1/0) with points lt 2 pt 5 title 'further peaks', \
     data index 0 using 1:($2 == 0 && sig($8) ? $6 : 1/0) with points lt 3 pt 7 title 'full width at 3/4 maximum', \
     for [c=1:words(control_files)] word(control_files, c) index 0 using 1:($2 == 0 && sig($8) ? $4 : 1/0) \
         with points lc rgb control_colour pt 4 ps 1.2 title 'peaks, control: '.word(control_names, c) noenhanced

# Fig. 8: positions of the Voronoi-histogram peaks (squares; leftmost and rightmost) and their
# full widths at 3/4 maximum (filled circles, where they exist) against compacity.
load dir.'style.gp'
set title 'Fig. 8: histogram peaks and 3/4-maximum widths'
set xlabel 'compacity C'
set ylabel 'density {/Symbol r} / width'
set key top left
plot data index 0 using 1:($2 == 0 ? $3 : 1/0) with linespoints lt 1 pt 5 title 'leftmost peak', \
     data index 0 using 1:($2 > 0 ? $3 : 1/0) with points lt 2 pt 5 title 'further peaks', \
     data index 0 using 1:5 with points lt 3 pt 7 title 'full width at 3/4 maximum'

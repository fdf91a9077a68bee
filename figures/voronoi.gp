# Normalised histograms of the c's Voronoi density, one panel per block (compacity).
compacities = system("grep '^# block.*C = ' '".data."' | sed -E 's/.*C = ([0-9.]+).*/\\1/'")
# Histogram blocks follow the peaks block in Fig. 8's table; Fig. 7's start at block 0.
first = system("grep '^# block' '".data."' | head -1 | grep -c peaks") + 0
panels = words(compacities)
set multiplot layout 2, (panels + 1) / 2 title title_text
set key top right font ',8'
set xrange [0:1]
set yrange [0:*]
set xlabel 'normalised density {/Symbol r}'
set ylabel 'probability density'
set style fill solid 0.5 border
letters = 'a b c d e f g h'
do for [k=0:panels-1] {
  set title sprintf('(%s) C = %.3f', word(letters, k+1), word(compacities, k+1) + 0)
  # Each control's histogram at the same compacity (its table has the same blocks), faint.
  plot data index k + first using 1:2 with boxes lt 1 title 'paper rule (unbounded cells discarded)', \
       data index k + first using 1:3 with histeps lt 2 title 'cells clipped to the box', \
       for [c=1:words(control_files)] word(control_files, c) index k + first using 1:2 with histeps \
           lc rgb control_colour lw 2 title 'control: '.word(control_names, c) noenhanced
}
unset multiplot

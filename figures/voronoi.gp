# Normalised histograms of the c's Voronoi density, one panel per block (compacity).
compacities = system("grep '^# block.*C = ' '".data."' | sed -E 's/.*C = ([0-9.]+).*/\\1/'")
# Histogram blocks follow the peaks block in Fig. 8's table; Fig. 7's start at block 0.
first = system("grep '^# block' '".data."' | head -1 | grep -c peaks") + 0
panels = words(compacities)
# Room at the bottom for the note that stands for the key, and the footer.
set multiplot layout 2, (panels + 1) / 2 title title_text margins 0.08, 0.99, 0.17, 0.92 spacing 0.06, 0.10
# The key, in words (the panels are too small for one): bars, line, and the faint control.
set label 994 "Bars: the paper's rule (unbounded cells discarded); its lowest bin holds c's at the walls, whose " \
    ."bounded cells reach past them.\nOrange line: cells clipped to the box. Grey dotted line: " \
    .(words(control_names) > 0 ? 'the control ('.control_names.', its mechanism removed).' : 'no control.') \
    at screen 0.01, 0.07 left font ',13' tc rgb '#333333' noenhanced
unset key
set xrange [0:1]
set yrange [0:*]
set style fill solid 0.5 border
letters = 'a b c d e f g h'
do for [k=0:panels-1] {
  set title sprintf('(%s) C = %.3f', word(letters, k+1), word(compacities, k+1) + 0) font ',15'
  if (int(k / ((panels + 1) / 2)) == 1) { set xlabel 'normalised density {/Symbol r}' } else { unset xlabel }
  if (k % ((panels + 1) / 2) == 0) { set ylabel 'probability density' } else { unset ylabel }
  # Each control's histogram at the same compacity (its table has the same blocks), faint.
  plot data index k + first using 1:2 with boxes lt 1 title "paper's rule", \
       data index k + first using 1:3 with histeps lt 2 title 'clipped to the box', \
       for [c=1:words(control_files)] word(control_files, c) index k + first using 1:2 with histeps \
           lc rgb control_colour lw 2 title 'control: '.word(control_names, c) noenhanced
}
unset multiplot

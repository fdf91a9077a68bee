# Normalised histograms of the c's Voronoi density, one panel per block (compacity).
compacities = system("grep '^# block' '".data."' | sed -E 's/.*C = ([0-9.]+).*/\\1/'")
panels = words(compacities)
set multiplot layout 2, (panels + 1) / 2 title title_text
unset key
set xrange [0:1]
set yrange [0:*]
set xlabel 'normalised density {/Symbol r}'
set ylabel 'probability density'
set style fill solid 0.5 border
letters = 'a b c d e f g h'
do for [k=0:panels-1] {
  set title sprintf('(%s) C = %.3f', word(letters, k+1), word(compacities, k+1) + 0)
  plot data index k using 1:2 with boxes lt 1
}
unset multiplot

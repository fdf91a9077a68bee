# Fig. 9: late-time available area with low noise (sigma -> 0.1 sigma), and the standard
# parameters at two compacities ("box points").
load dir.'style.gp'
title_text = 'Fig. 9: low noise, {/Symbol s} -> 0.1 {/Symbol s}'
set xlabel 'compacity C'
set ylabel 'available area (late time)'
series_title(k) = k == 0 ? '{/Symbol s} -> 0.1 {/Symbol s}' : 'standard parameters'
load dir.'saturation.gp'

# Fig. 11: late-time available area against the noise strength, C = 0.498, gamma -> 2 gamma.
load dir.'style.gp'
title_text = 'Fig. 11: noise scan at C = 0.498'
set xlabel '{/Symbol s} / {/Symbol s}_{standard}'
set ylabel 'available area (late time)'
set logscale x
series_title(k) = 'late-time value'
load dir.'saturation.gp'

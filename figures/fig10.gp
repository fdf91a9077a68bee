# Fig. 10: identical species (standard p parameters), only the p's driven, all r = 1.
load dir.'style.gp'
title_text = 'Fig. 10: identical species, only p''s driven, r = 1'
set xlabel 'compacity C'
set ylabel 'available area (late time)'
series_title(k) = 'late-time value'
load dir.'saturation.gp'

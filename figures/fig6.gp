# Fig. 6: saturated available area against compacity (two runs per point), and the
# standard scene without oscillatory driving (Sec. IV A) for comparison.
load dir.'style.gp'
title_text = 'Fig. 6: saturated available area for the p''s'
set xlabel 'compacity C'
set ylabel 'available area (late time)'
series_title(k) = k == 0 ? 'standard (mean of 2 runs)' : 'no oscillatory driving'
load dir.'saturation.gp'

# Fig. 6: saturated available area against compacity (several runs per point, the caption's
# two), and the standard scene without oscillatory driving (Sec. IV A) for comparison.
load dir.'style.gp'
title_text = 'Fig. 6: saturated available area for the p''s'
set xlabel 'compacity C'
set ylabel 'available area (late time)'
series_title(k) = k == 0 ? sprintf('standard (mean of %s runs)', runs_per_point) : 'no oscillatory driving'
load dir.'saturation.gp'

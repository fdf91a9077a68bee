# Fig. 3: mean stripe width W against time, one curve per compacity (W every 0.0209 s).
load dir.'style.gp'
title_text = 'Fig. 3: mean stripe width W(t)'
set ylabel 'W (mm)'
# The table is in m; lengths are drawn in mm.
yscale = 1e3
load dir.'time_series.gp'

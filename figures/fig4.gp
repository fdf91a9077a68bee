# Fig. 4: fractional area available to the p's against time, one curve per compacity.
load dir.'style.gp'
title_text = 'Fig. 4: available area for the p''s'
set ylabel 'available area (fraction of L_x L_y)'
load dir.'time_series.gp'

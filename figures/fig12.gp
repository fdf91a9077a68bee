# Fig. 12: as Fig. 10 with every coefficient of restitution 0.1.
load dir.'style.gp'
title_text = 'Fig. 12: as Fig. 10 with all r = 0.1'
set xlabel 'compacity C'
set ylabel 'available area (late time)'
series_title(k) = 'late-time value'
load dir.'saturation.gp'

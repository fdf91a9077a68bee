# The Fig. 14 study: each reading of what the caption leaves open, at two compacities.
load dir.'style.gp'
title_text = 'Fig. 14 readings (quarter tray; labels: C)'
series_title(k) = word('"as read" "noise: dot product" "{/Symbol s}_p -> 2{/Symbol s}_p, both axes" "first-order update" "300 s" "c''s cold on both axes"', k + 1)
load dir.'studies/study.gp'

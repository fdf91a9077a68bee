# The Fig. 12 study: each reading of what the text leaves open, at the high-compacity end.
load dir.'style.gp'
title_text = 'Fig. 12 readings (quarter tray; labels: C, or {/Symbol s}/{/Symbol s}_{standard} at C = 0.65)'
series_title(k) = word('"as read" "noise: dot product" "{/Symbol g} -> 2{/Symbol g}" "end walls at rest" "first-order update" "walls at Table I''s r" "300 s" "noise scaled"', k + 1)
load dir.'studies/study.gp'

# The Fig. 5 onset study: the standard scene on the quarter tray under the noise's two readings.
load dir.'style.gp'
title_text = 'Fig. 5 onset: available area rise under the two noise readings (quarter tray; labels: C)'
series_title(k) = word('"per component 2{/Symbol s}^2 (granseg)" "dot product: {/Symbol s}^2 each"', k + 1)
load dir.'studies/study.gp'

# Fig. 1: coarsening into domains on 1/4 of the tray, C = 0.672, six times (p's black).
load dir.'style.gp'
title_text = 'Fig. 1: coarsening, C = 0.672'
times = system("grep '^# block' '".data."' | sed -E 's/.*t = ([0-9.e+-]+) s.*/\\1/'")
panel_title(k) = sprintf('t = %.2f s', word(times, k+1) + 0)
rows = 3
cols = 2
load dir.'snapshots.gp'

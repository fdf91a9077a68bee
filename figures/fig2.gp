# Fig. 2: binary gas, segregation liquid and stripes (C = 0.446, 0.582, 0.717; p's black).
load dir.'style.gp'
title_text = 'Fig. 2: gas, liquid, stripes'
times = system("grep '^# block' '".data."' | sed -E 's/.*t = ([0-9.e+-]+) s.*/\\1/'")
compacities = system("grep '^# block' '".data."' | sed -E 's/.*C = ([0-9.]+).*/\\1/'")
panel_title(k) = sprintf('C = %.3f, t = %.0f s', word(compacities, k+1) + 0, word(times, k+1) + 0)
rows = 2
panels = 3
cols = 2
domain_panel = 'anisotropy'
load dir.'snapshots.gp'

# Fig. 2: binary gas, segregation liquid and stripes (C = 0.446, 0.582, 0.717; p's black).
load dir.'style.gp'
title_text = 'Fig. 2: gas, liquid, stripes'
labels = system("grep '^# block' '".data."' | sed -E 's/.*t = ([0-9.e+-]+) s, C = ([0-9.]+).*/C=\\2,t=\\1s/'")
panel_title(k) = word(labels, k+1)
rows = 3
cols = 1
load dir.'snapshots.gp'

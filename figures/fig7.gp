# Fig. 7: normalised histograms of the c's Voronoi density over steady-state frames.
load dir.'style.gp'
title_text = 'Fig. 7: Voronoi density histograms'
load dir.'voronoi.gp'

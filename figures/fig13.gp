# Fig. 13 snapshot (p's black); see paper_params/figures.toml.
load dir.'style.gp'
title_text = 'Fig. 13: no driving, {/Symbol s}_c -> 0.05 {/Symbol s}_c'
times = system("grep '^# block' '".data."' | sed -E 's/.*t = ([0-9.e+-]+) s.*/\\1/'")
compacities = system("grep '^# block' '".data."' | sed -E 's/.*C = ([0-9.]+).*/\\1/'")
panel_title(k) = sprintf('C = %.3f, t = %.0f s', word(compacities, k+1) + 0, word(times, k+1) + 0)
rows = 2
cols = 2
panels = 3
domain_panel = 'walls'
load dir.'snapshots.gp'

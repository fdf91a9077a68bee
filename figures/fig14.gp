# Fig. 14 snapshot (p's black); see paper_params/figures.toml.
load dir.'style.gp'
title_text = 'Fig. 14: {/Symbol s}_{cx} -> 0.05 {/Symbol s}_{cx}, {/Symbol s}_{px} -> 2 {/Symbol s}_{px}, end walls driving'
times = system("grep '^# block' '".data."' | sed -E 's/.*t = ([0-9.e+-]+) s.*/\\1/'")
compacities = system("grep '^# block' '".data."' | sed -E 's/.*C = ([0-9.]+).*/\\1/'")
panel_title(k) = sprintf('C = %.3f, t = %.0f s', word(compacities, k+1) + 0, word(times, k+1) + 0)
rows = 2
cols = 3
panels = 4
domain_panel = 'walls'
load dir.'snapshots.gp'

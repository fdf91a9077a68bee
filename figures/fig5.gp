# Fig. 5: saturated stripe width against compacity, several runs per point (the caption's two;
# error bar: the scatter between runs pooled over the scan, docs/figures.md), with the
# square-root and sigmoid fits and the experimental transition (inset).
load dir.'style.gp'
load extra
set title 'Fig. 5: saturated stripe width W_{sat}(C)'
set xlabel 'compacity C'
set ylabel 'W_{sat} (mm)'
# The table is in m; lengths are drawn in mm.
mm = 1e3
set key top left
sqrt_form(x) = mm * (x < sqrt_C_t ? sqrt_B : sqrt_B + sqrt_D * sqrt(x - sqrt_C_t))
sigmoid_form(x) = mm * (sigmoid_B + sigmoid_D / (1 + exp(-(x - sigmoid_C_t) / sigmoid_width)))
set object 1 rect from experiment_Ct - experiment_Ct_err, graph 0 to experiment_Ct + experiment_Ct_err, graph 1 \
    fc rgb '#d5d8dc' fs solid 0.5 noborder behind
set arrow 1 from experiment_Ct, graph 0 to experiment_Ct, graph 1 nohead dt 3 lc rgb 'gray30'
set label 1 sprintf('experiment: C_t = %.3f {/Symbol \261} %.3f', experiment_Ct, experiment_Ct_err) \
    at experiment_Ct, graph 0.95 center font ',13'
set samples 400
plot data index 0 using 1:($2*mm):($3*mm) with yerrorbars lt 1 ps 1.5 title sprintf('simulation (mean of %s runs)', runs_per_point), \
     (sqrt_ok ? sqrt_form(x) : 1/0) with lines lt 2 title (sqrt_ok ? sprintf('square root, C_t = %.3f {/Symbol \261} %.3f', sqrt_C_t, sqrt_C_t_err) : 'square-root fit failed'), \
     (sigmoid_ok ? sigmoid_form(x) : 1/0) with lines lt 3 title (sigmoid_ok ? sprintf('sigmoid, C_t = %.3f {/Symbol \261} %.3f', sigmoid_C_t, sigmoid_C_t_err) : 'sigmoid fit failed'), \
     for [k=1:words(control_files)] word(control_files, k) index 0 using 1:($2*mm):($3*mm) with yerrorbars \
         lc rgb control_colour pt 6 ps 1.2 title 'control: '.word(control_names, k) noenhanced

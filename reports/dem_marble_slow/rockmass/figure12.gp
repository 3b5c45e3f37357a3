# gnuplot script written by gbmlab: sigma1/sigma_ci against sigma3/sigma_ci.
# Re-run with `gnuplot figure12.gp` in this folder; it writes figure12.png and figure12.svg.
if (!exists("suffix")) suffix = ''
set terminal pngcairo size 1100,800 font 'Sans,11'
set output 'figure12.png'.suffix
set datafile separator ','
set xlabel 'σ_3 / σ_{ci}   (σ_{ci} = 71.8 MPa, compression positive)'
set ylabel 'σ_1 / σ_{ci}'
set key left top box opaque
set grid
set xzeroaxis
set arrow 1 from 0.29258,1.83748 to 0.29258,2.02815 lc rgb '#888888' lw 4 filled
set arrow 2 from 0.08000, graph 0 to 0.08000, graph 1 nohead dt 3 lc rgb '#555555'
set label 1 'confined: σ_3 > 0.08 σ_{ci}' at 0.08000, graph 0.05 offset 0.5,0 tc rgb '#555555'
set label 2 sprintf('GSI %.1f → %.1f', 87.37366192488729, 92.55072715605621) at 0.29258,1.93281 offset 1,0 tc rgb '#555555'
set title 'Damaged rock against Hoek-Brown / GSI (after Bahrani et al., Figure 12)'
plot 'figure12_curves.csv' skip 1 using 2:($3/71.77603007144123) with lines lw 2 lc rgb '#1f4e9c' title 'intact HB (s = 1)', \
     '' skip 1 using 2:($4/71.77603007144123) with lines lw 2 lc rgb '#c0392b' title sprintf('GSI_{eq} = %.1f (C_s = 9.0)', 87.37366192488729), \
     '' skip 1 using 2:($5/71.77603007144123) with lines lw 2 dt 2 lc rgb '#27ae60' title sprintf('apparent GSI = %.1f (confined fit)', 92.55072715605621), \
     '' skip 1 using 2:($7/71.77603007144123) with lines lw 1 dt 4 lc rgb '#7f8c8d' title 'two-branch Mohr-Coulomb (Patton)', \
     'intact_points.csv' skip 1 using ($1/71.77603007144123):($2/71.77603007144123) with points pt 7 ps 1.2 lc rgb '#1f4e9c' title 'intact data', \
     'figure12_points.csv' skip 1 using 16:17 with points pt 5 ps 1.2 lc rgb '#c0392b' title 'damaged data'
set terminal svg size 1100,800 font 'Sans,11' background rgb 'white'
set output 'figure12.svg'.suffix
replot
unset output

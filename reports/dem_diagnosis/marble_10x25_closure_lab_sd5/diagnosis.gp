# gnuplot script written by gbmlab diagnose --model dem-gbm; re-run with `gnuplot diagnosis.gp` here.
if (!exists("suffix")) suffix = ''
set terminal pngcairo size 1000,700 font 'Sans,11'
set output 'diagnosis.png'.suffix
set datafile separator ','
set xlabel 'σ_3 (MPa)'
set ylabel 'σ_1 at peak (MPa)'
set key left top box opaque
set grid
set title 'DEM diagnosis: lab data, base simulation and base + nothing added' noenhanced
comp(c) = strcol(2) eq "tension" ? NaN : c
plot 'disagreement.csv' skip 1 using 3:(comp($4)):5 with yerrorbars pt 7 ps 1.2 lc rgb '#333333' title 'lab (± σ used)', \
     '' skip 1 using 3:(comp($6)) with linespoints pt 4 lw 2 lc rgb '#c0392b' title 'base (surrogate)', \
     '' skip 1 using 3:(comp($7)) with linespoints pt 6 lw 2 lc rgb '#27ae60' title 'final (surrogate)', \
     '' skip 1 using 3:(comp($9)) with points pt 5 ps 1.3 lc rgb '#c0392b' title 'base, run by the DEM', \
     '' skip 1 using 3:(comp($10)) with points pt 7 ps 1.3 lc rgb '#27ae60' title 'final, run by the DEM'
unset output

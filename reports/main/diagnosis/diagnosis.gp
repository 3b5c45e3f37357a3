# gnuplot script written by gbmlab diagnose; re-run with `gnuplot diagnosis.gp` here.
if (!exists("suffix")) suffix = ''
set terminal pngcairo size 1000,700 font 'Sans,11'
set output 'diagnosis.png'.suffix
set datafile separator ','
set xlabel 'σ_3 (MPa, compression positive)'
set ylabel 'σ_1 at peak (MPa)'
set key left top box opaque
set grid
set title 'Diagnosis of hb-gsi: base (GSI_eq = 94.1) and base + tension_cutoff' noenhanced
rock(c) = (strstrt(strcol(2), "intact") || strcol(2) eq "tension") ? NaN : c
intact(c) = strstrt(strcol(2), "intact") ? c : NaN
plot 'diagnosis_curves.csv' skip 1 using 1:4 with lines lw 1 dt 2 lc rgb '#1f4e9c' title 'intact envelope (refitted)', \
     '' skip 1 using 1:2 with lines lw 2 lc rgb '#c0392b' title 'base model (GSI_{eq}, C_s = 9)', \
     '' skip 1 using 1:3 with lines lw 2 lc rgb '#27ae60' title 'augmented model', \
     'disagreement.csv' skip 1 using 3:(intact($4)):5 with yerrorbars pt 6 ps 1 lc rgb '#1f4e9c' title 'intact rock (± σ)', \
     '' skip 1 using 3:(rock($4)):5 with yerrorbars pt 7 ps 1 lc rgb '#c0392b' title 'rock mass, measured (± σ)'
unset output

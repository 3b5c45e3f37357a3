# gnuplot script written by gbmlab: simulated envelopes beside the lab data.
# Re-run with `gnuplot envelopes.gp` in this folder; it writes envelopes.png.
if (!exists("suffix")) suffix = ''
set terminal pngcairo size 1000,750 font 'Sans,11'
set output 'envelopes.png'.suffix
set xlabel 'σ_3 [MPa] (tension tests at σ_3 = -σ_t)'
set ylabel 'σ_1 at peak [MPa]'
set key left top box opaque
set grid
set offsets graph 0.02, graph 0.04, graph 0.05, 0
set title 'Virtual lab (2D biaxial for triaxial) against Wombeyan marble'
plot 'envelopes.dat' index 0 using 1:2:3 with yerrorlines lw 2 pt 7 lc rgb '#1f4e9c' title 'intact: gbmlab (mean ± sd)', \
     'envelopes.dat' index 1 using 1:2 with points pt 4 ps 1.5 lw 2 lc rgb '#1f4e9c' title 'intact: lab', \
     'envelopes.dat' index 2 using 1:2:3 with yerrorlines lw 2 pt 7 lc rgb '#c0392b' title 'granulated: gbmlab (mean ± sd)', \
     'envelopes.dat' index 3 using 1:2 with points pt 4 ps 1.5 lw 2 lc rgb '#c0392b' title 'granulated: lab'
unset output

# gnuplot script written by gbmlab diagnose --model dem-gbm: cracks coloured as Bahrani et al.'s Figure 11
if (!exists("suffix")) suffix = ''
set terminal pngcairo size 520,1160 font 'Sans,10'
set output 'cracks_base.png'.suffix
set size ratio -1
set xrange [0:10]
set yrange [0:25]
set xlabel 'x (mm)'
set ylabel 'y (mm)'
set key outside bottom center horizontal
set title 'base: sigma3 = 35 MPa, seed 1: 765 cracks, peak 146 MPa' noenhanced
only(t) = ($5 == t ? $2 : NaN)
plot 'cracks_base_grains.dat' using 1:2 with lines lc rgb '#bbbbbb' lw 0.5 notitle, \
     'cracks_base.dat' using 1:(only(0)):3:4 with vectors nohead lc rgb '#ff69b4' lw 1.5 title 'inter-grain tensile', \
     '' using 1:(only(1)):3:4 with vectors nohead lc rgb '#000000' lw 1.5 title 'inter-grain shear', \
     '' using 1:(only(2)):3:4 with vectors nohead lc rgb '#e31a1c' lw 1.5 title 'intra-grain tensile', \
     '' using 1:(only(3)):3:4 with vectors nohead lc rgb '#1f78b4' lw 1.5 title 'intra-grain shear'
unset output
# gnuplot script written by gbmlab diagnose --model dem-gbm: cracks coloured as Bahrani et al.'s Figure 11
if (!exists("suffix")) suffix = ''
set terminal pngcairo size 520,1160 font 'Sans,10'
set output 'cracks_final.png'.suffix
set size ratio -1
set xrange [0:10]
set yrange [0:25]
set xlabel 'x (mm)'
set ylabel 'y (mm)'
set key outside bottom center horizontal
set title 'final: sigma3 = 35 MPa, seed 1: 906 cracks, peak 152.6 MPa' noenhanced
only(t) = ($5 == t ? $2 : NaN)
plot 'cracks_final_grains.dat' using 1:2 with lines lc rgb '#bbbbbb' lw 0.5 notitle, \
     'cracks_final.dat' using 1:(only(0)):3:4 with vectors nohead lc rgb '#ff69b4' lw 1.5 title 'inter-grain tensile', \
     '' using 1:(only(1)):3:4 with vectors nohead lc rgb '#000000' lw 1.5 title 'inter-grain shear', \
     '' using 1:(only(2)):3:4 with vectors nohead lc rgb '#e31a1c' lw 1.5 title 'intra-grain tensile', \
     '' using 1:(only(3)):3:4 with vectors nohead lc rgb '#1f78b4' lw 1.5 title 'intra-grain shear'
unset output

# fig4: Total volume fraction Phi_T,i and mean coordination number CN_i at the inflection as a function of the structural volume fraction Phi_S between 0.2 and 0.55, n = 0.5 (N_S 4000, N_V 2000): Phi_T,i = 61.5 +- 0.5 %, CN_i rising with Phi_S.
set terminal svg size 900,600 dynamic enhanced
set output 'plot.svg'
set datafile separator ','
set key top left
set grid
set xlabel 'Phi_S'
set ylabel 'Phi_{T,i}'
set y2label 'CN_i'
set ytics nomirror
set y2tics
plot 'inflection.csv' using 4:12:13 with yerrorbars pt 7 title 'Phi_{T,i}', 0.615 with lines dt 2 lc rgb 'black' title 'published 0.615', 'inflection.csv' using 4:8:9 axes x1y2 with yerrorbars pt 9 title 'CN_i'
set terminal pngcairo size 900,600 enhanced
set output 'plot.png'
replot

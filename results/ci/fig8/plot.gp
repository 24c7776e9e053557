# fig8: dCN/dq|_i as a function of K_n (runs of Fig. 6): 410.3 K_n^0.2 for K_n <= 1e-4 (Eq. 3, R^2 0.997), a plateau above, kink at K_n^c = 3.5e-4.
set terminal svg size 900,600 dynamic enhanced
set output 'plot.svg'
set datafile separator ','
set key top left
set grid
set logscale x
set xlabel 'K_n = k_{nV} / k_{nS}'
set logscale y
set ylabel 'dCN/dq|_i'
plot 'inflection.csv' using 5:10:11 with yerrorbars pt 7 title 'reproduced', (x <= 1e-4 ? 410.3*x**0.2 : 1/0) dt 2 title 'Eq. 3: 410.3 K_n^{0.2}'
set terminal pngcairo size 900,600 enhanced
set output 'plot.png'
replot

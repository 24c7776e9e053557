# fig3: Mean coordination number at the inflection CN_i as a function of q_i for the runs of Fig. 2, with the fit CN_i = 5.6 q_i^2 + K (Eqs. 9-10, R^2 0.76); the points with q_i near 1 deviate.
set terminal svg size 900,600 dynamic enhanced
set output 'plot.svg'
set datafile separator ','
set key top left
set grid
set xlabel 'q_i'
set ylabel 'CN_i'
plot 'inflection.csv' using 6:8:7:9 with xyerrorbars pt 7 title 'reproduced', 0.369073*x**2 + 2.57802 title 'fit: 0.369 q_i^2 + 2.58', 5.6*x**2 + 2.57802 dt 2 title 'Eq. 10: 5.6 q_i^2 + K'
set terminal pngcairo size 900,600 enhanced
set output 'plot.png'
replot

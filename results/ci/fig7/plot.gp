# fig7: q_i as a function of the stiffness ratio K_n = k_nV/k_nS for both k_nS (runs of Fig. 6): q_i = 0.02 ln K_n + 1.16 for K_n <= 1e-4 (Eq. 2, R^2 0.993), a plateau q_i ~ 1.022 (Phi_T 0.61) above, crossover K_n^c = 5.4e-4.
set terminal svg size 900,600 dynamic enhanced
set output 'plot.svg'
set datafile separator ','
set key top left
set grid
set logscale x
set xlabel 'K_n = k_{nV} / k_{nS}'
set ylabel 'q_i'
plot 'inflection.csv' using 5:6:7 with yerrorbars pt 7 title 'reproduced', (x <= 1e-4 ? 0.02*log(x)+1.16 : 1/0) dt 2 title 'Eq. 2', (x >= 5.4e-4 ? 1.022 : 1/0) dt 3 title 'plateau 1.022'
set terminal pngcairo size 900,600 enhanced
set output 'plot.png'
replot

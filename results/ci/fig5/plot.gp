# fig5: Scaling of the coordination number above the inflection, (CN - CN_i) ~ (Phi_T - Phi_T,i)^beta (Eq. 13), for the runs of Figs. 2 (beta_n = 0.39 +- 0.04) and 4 (beta_Phi = 0.35 +- 0.03); all together 0.37 +- 0.04, R^2 > 0.999.
set terminal svg size 900,600 dynamic enhanced
set output 'plot.svg'
set datafile separator ','
set key top left
set grid
set xlabel 'case'
set ylabel 'beta'
plot 'beta.csv' using 0:6:7 with yerrorbars pt 7 title 'beta per case', 0.37 with lines dt 2 lc rgb 'black' title 'published 0.37 (all)'
set terminal pngcairo size 900,600 enhanced
set output 'plot.png'
replot

# fig2: q_i normalised by n^(-1/3) at the inflection point (left) and dCN/dq|_i normalised by n^(-1/3) (right) as a function of n = N_V/N_S, Phi_S 0.4; N_S 8000 with N_V 400-16000 and N_S 4000 with N_V 2000 and 4000 (Eqs. 7, 8; Phi_T,i from Eq. 1).
set terminal svg size 900,600 dynamic enhanced
set output 'plot.svg'
set datafile separator ','
set key top left
set grid
set logscale x
set xlabel 'n = N_V / N_S'
set ylabel 'q_i n^{1/3}'
set y2label 'dCN/dq|_i n^{1/3}'
set ytics nomirror
set y2tics
plot 'inflection.csv' using 3:14 with points pt 7 ps 1.5 title 'q_i n^{1/3}', 0.82 with lines dt 2 lc rgb 'black' title 'Eq. 7: 0.82', 'inflection.csv' using 3:15 axes x1y2 with points pt 9 ps 1.5 title 'dCN/dq|_i n^{1/3}', 9.16 axes x1y2 with lines dt 3 lc rgb 'black' title 'Eq. 8: 9.16'
set terminal pngcairo size 900,600 enhanced
set output 'plot.png'
replot

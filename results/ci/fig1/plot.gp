# fig1: Mean coordination number CN as a function of the void- to structural particle radius ratio q, using 8000 structural particles, 2000 void-particles and a volume fraction of 0.4: stage I (low slope), II (steep, with the inflection), III (dense).
set terminal svg size 900,600 dynamic enhanced
set output 'plot.svg'
set datafile separator ','
set key top left
set grid
set xlabel 'q = r_V / r_S'
set ylabel 'CN'
set arrow from 1.23741, graph 0 to 1.23741, graph 1 nohead dt 2 lc rgb 'gray40'
set label 'q_i = 1.24' at 1.23741, graph 0.95 offset 1,0
plot 'curve.csv' using 1:5 with lines lw 1 lc rgb '#a0a0c0' title 'seeds', 'curve.csv' using 1:6 with lines lw 1 lc rgb '#a0a0c0' title '', 'curve.csv' using 1:7 with lines lw 1 lc rgb '#a0a0c0' title '', 'curve.csv' using 1:2 with lines lw 3 lc rgb '#1f3fbf' title 'mean of 3 seeds'
set terminal pngcairo size 900,600 enhanced
set output 'plot.png'
replot

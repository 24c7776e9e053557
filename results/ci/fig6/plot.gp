# fig6: CN(q) for void-particle normal stiffnesses k_nV from 1e-5 to 1e3 N/m with k_nS 1e3 N/m, and 1e-5 to 1e2 N/m with k_nS 1e2 N/m; n 0.5, Phi_S 0.4; k_nS/k_sS = 1e5 and k_nV/k_sV = 1e4. Softer voids shift the transition to smaller q and smooth it.
set terminal svg size 900,600 dynamic enhanced
set output 'plot.svg'
set datafile separator ','
set key top left
set grid
set xlabel 'q'
set ylabel 'CN'
set key outside right
plot 'curve_knS1e+03_knV1e-01.csv' using 1:2 with lines lw 2 title 'k_{nS} 1e+03, K_n 0.0001', 'curve_knS1e+03_knV1e+00.csv' using 1:2 with lines lw 2 title 'k_{nS} 1e+03, K_n 0.001', 'curve_knS1e+03_knV1e+01.csv' using 1:2 with lines lw 2 title 'k_{nS} 1e+03, K_n 0.01', 'curve_knS1e+03_knV1e+02.csv' using 1:2 with lines lw 2 title 'k_{nS} 1e+03, K_n 0.1', 'curve_knS1e+03_knV1e+03.csv' using 1:2 with lines lw 2 title 'k_{nS} 1e+03, K_n 1', 'curve_knS1e+02_knV1e-02.csv' using 1:2 with lines lw 2 title 'k_{nS} 1e+02, K_n 0.0001', 'curve_knS1e+02_knV1e+01.csv' using 1:2 with lines lw 2 title 'k_{nS} 1e+02, K_n 0.1'
set terminal pngcairo size 900,600 enhanced
set output 'plot.png'
replot

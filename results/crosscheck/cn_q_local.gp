# CN(q) of both engines (mean over seeds, band: +- one seed-to-seed standard deviation).
# gnuplot cn_q_local.gp  (writes cn_q_local.png and cn_q_local.svg)
set datafile separator ','
set datafile columnheaders
set key top left
set grid
set xlabel 'q = r_V / r_S'
set ylabel 'CN (structural neighbours within 1.01 x 2 r_S)'
set title "Paper's local damping (local, d 0.7): engine vs LIGGGHTS emulation" noenhanced
set style fill transparent solid 0.25 noborder
p = "plot 'curves_local.csv' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#1f77b4' notitle, '' using 1:($4-$5):($4+$5) with filledcurves lc rgb '#d62728' notitle, '' using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'engine (5 seeds)', '' using 1:4 with lines lw 2 dt 2 lc rgb '#d62728' title 'LIGGGHTS (5 seeds)'"
set terminal pngcairo size 900,600 noenhanced
set output 'cn_q_local.png'
eval p
set terminal svg size 900,600 noenhanced
set output 'cn_q_local.svg'
eval p

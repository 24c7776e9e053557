# CN(q) of both engines (mean over seeds, band: +- one seed-to-seed standard deviation).
# gnuplot cn_q_ranks.gp  (writes cn_q_ranks.png and cn_q_ranks.svg)
set datafile separator ','
set datafile columnheaders
set key top left
set grid
set xlabel 'q = r_V / r_S'
set ylabel 'CN (structural neighbours within 1.01 x 2 r_S)'
set title "MPI ranks: LIGGGHTS 1 rank vs LIGGGHTS 2 ranks" noenhanced
set style fill transparent solid 0.25 noborder
p = "plot 'curves_ranks.csv' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#1f77b4' notitle, '' using 1:($4-$5):($4+$5) with filledcurves lc rgb '#d62728' notitle, '' using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'LIGGGHTS 1 rank (5 seeds)', '' using 1:4 with lines lw 2 dt 2 lc rgb '#d62728' title 'LIGGGHTS 2 ranks (5 seeds)'"
set terminal pngcairo size 900,600 noenhanced
set output 'cn_q_ranks.png'
eval p
set terminal svg size 900,600 noenhanced
set output 'cn_q_ranks.svg'
eval p

# crossengine: Cross-engine check of selected cases: Fig. 1's case (n 0.25), one point of Fig. 2 (n 1) and one soft-void point of Fig. 6 (K_n 1e-4, relaxed 300 t0 per cycle, three times its time scale t0 / sqrt(K_n): at 30 t0 the engine's curve has no inflection), each run by the in-house engine and by LIGGGHTS from the same start, with viscous damping in both (the same physics: the engines must agree within their seed-to-seed scatter) and with the paper's local damping against its LIGGGHTS emulation (reported). Fixed relaxation lengths: LIGGGHTS cannot evaluate the engine's adaptive stop rules.
set terminal svg size 900,600 dynamic enhanced
set output 'plot.svg'
set datafile separator ','
set title 'Cross-engine: CN(q), engine (solid) against LIGGGHTS (dashed), viscous damping in both'
set xlabel 'q = r_V / r_S'
set ylabel 'CN'
set key left top noenhanced font ',9'
set grid
plot 'curves_case0.csv' every ::1 using 1:2 with lines lw 2 lc 1 title 'expansion.q_max 1.8, structural.count 400, voids.count 100', '' every ::1 using 1:4 with lines lw 2 dt 2 lc 1 notitle, \
     'curves_case1.csv' every ::1 using 1:2 with lines lw 2 lc 2 title 'expansion.q_max 1.2, structural.count 300, voids.count 300', '' every ::1 using 1:4 with lines lw 2 dt 2 lc 2 notitle, \
     'curves_case2.csv' every ::1 using 1:2 with lines lw 2 lc 3 title 'expansion.q_max 2.0, expansion.relaxation.length 300, expansion.relaxation.mode "fixed", structural.count 300, voids.count 150, voids.k_n 0.1, voids.k_s 1e-05', '' every ::1 using 1:4 with lines lw 2 dt 2 lc 3 notitle
set terminal pngcairo size 900,600 enhanced
set output 'plot.png'
replot

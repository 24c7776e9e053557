set terminal svg size 1100,800 dynamic enhanced
set output 'plot.svg'
set logscale xy
set format y '10^{%L}'
set key inside right top font ',8' noenhanced
set grid
set multiplot layout 2,2 title 'fig6_Kn1: |error| against run time (grey: seed-to-seed band)' noenhanced
set xlabel 'run time per run (s)'
set ylabel '|error of q_i|'
unset object
set object 1 rect from graph 0, graph 0 to graph 1, first 0.00256578 behind fillcolor rgb '#dddddd' fillstyle solid noborder
plot 'dt_safety.dat' using 1:2:(($2-$3)>0 ? $2-$3 : $2/10):($2+$3) with yerrorlines title 'dt_safety'
set xlabel 'run time per run (s)'
set ylabel '|error of CN_i|'
unset object
set object 1 rect from graph 0, graph 0 to graph 1, first 0.150852 behind fillcolor rgb '#dddddd' fillstyle solid noborder
plot 'dt_safety.dat' using 1:4:(($4-$5)>0 ? $4-$5 : $4/10):($4+$5) with yerrorlines title 'dt_safety'
set xlabel 'run time per run (s)'
set ylabel '|error of dCN/dq|_i|'
unset object
set object 1 rect from graph 0, graph 0 to graph 1, first 3.09121 behind fillcolor rgb '#dddddd' fillstyle solid noborder
plot 'dt_safety.dat' using 1:6:(($6-$7)>0 ? $6-$7 : $6/10):($6+$7) with yerrorlines title 'dt_safety'
set xlabel 'run time per run (s)'
set ylabel '|error of {/Symbol F}_{T,i}|'
unset object
set object 1 rect from graph 0, graph 0 to graph 1, first 0.0013846 behind fillcolor rgb '#dddddd' fillstyle solid noborder
plot 'dt_safety.dat' using 1:8:(($8-$9)>0 ? $8-$9 : $8/10):($8+$9) with yerrorlines title 'dt_safety'
unset multiplot
set terminal pngcairo size 1100,800 enhanced
set output 'plot.png'
set logscale xy
set format y '10^{%L}'
set key inside right top font ',8' noenhanced
set grid
set multiplot layout 2,2 title 'fig6_Kn1: |error| against run time (grey: seed-to-seed band)' noenhanced
set xlabel 'run time per run (s)'
set ylabel '|error of q_i|'
unset object
set object 1 rect from graph 0, graph 0 to graph 1, first 0.00256578 behind fillcolor rgb '#dddddd' fillstyle solid noborder
plot 'dt_safety.dat' using 1:2:(($2-$3)>0 ? $2-$3 : $2/10):($2+$3) with yerrorlines title 'dt_safety'
set xlabel 'run time per run (s)'
set ylabel '|error of CN_i|'
unset object
set object 1 rect from graph 0, graph 0 to graph 1, first 0.150852 behind fillcolor rgb '#dddddd' fillstyle solid noborder
plot 'dt_safety.dat' using 1:4:(($4-$5)>0 ? $4-$5 : $4/10):($4+$5) with yerrorlines title 'dt_safety'
set xlabel 'run time per run (s)'
set ylabel '|error of dCN/dq|_i|'
unset object
set object 1 rect from graph 0, graph 0 to graph 1, first 3.09121 behind fillcolor rgb '#dddddd' fillstyle solid noborder
plot 'dt_safety.dat' using 1:6:(($6-$7)>0 ? $6-$7 : $6/10):($6+$7) with yerrorlines title 'dt_safety'
set xlabel 'run time per run (s)'
set ylabel '|error of {/Symbol F}_{T,i}|'
unset object
set object 1 rect from graph 0, graph 0 to graph 1, first 0.0013846 behind fillcolor rgb '#dddddd' fillstyle solid noborder
plot 'dt_safety.dat' using 1:8:(($8-$9)>0 ? $8-$9 : $8/10):($8+$9) with yerrorlines title 'dt_safety'
unset multiplot

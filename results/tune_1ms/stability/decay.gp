set terminal pngcairo size 800,550 font 'Sans,10'
set output 'decay.png'
set title 'Perturbation decay: predicted |lambda| 1.461348, measured 254.247399'
set logscale y
set format y '10^{%L}'
set grid
set xlabel 'stride k'
set ylabel 'scaled deviation'
set key top right
plot 'decay.dat' index 0 using 1:2 with linespoints pt 7 title 'modal norm (+)', 'decay.dat' index 0 using 1:3 with linespoints pt 4 dt 2 title 'state norm (+)', 'decay.dat' index 0 using 1:4 with lines lw 2 lc rgb 'black' dt 3 title 'predicted', \
  'decay.dat' index 1 using 1:2 with linespoints pt 7 title 'modal norm (-)', 'decay.dat' index 1 using 1:3 with linespoints pt 4 dt 2 title 'state norm (-)', 'decay.dat' index 1 using 1:4 with lines lw 2 lc rgb 'black' dt 3 title ''

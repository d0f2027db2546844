set terminal pngcairo size 700,700 font 'Sans,10'
set output 'multipliers.png'
set title 'Floquet multipliers, x_d = 0.50 m/s (spectral radius excl. neutral 0.533962, stable)'
set size square
set grid
set parametric
set trange [0:2*pi]
set xrange [-1.2:1.2]
set yrange [-1.2:1.2]
set xlabel 'Re {/Symbol l}'
set ylabel 'Im {/Symbol l}'
set key outside bottom center horizontal
plot cos(t), sin(t) with lines lc rgb 'gray40' title 'unit circle', \
  'multipliers.dat' using ($4==0?$1:1/0):2 with points pt 7 ps 1.5 lc rgb '#1a9850' title 'stable', \
  'multipliers.dat' using ($4==1?$1:1/0):2 with points pt 7 ps 1.5 lc rgb '#d73027' title 'unstable', \
  'multipliers.dat' using ($4==2?$1:1/0):2 with points pt 7 ps 1.5 lc rgb '#fc8d59' title 'marginal', \
  'multipliers.dat' using ($4==3?$1:1/0):2 with points pt 6 ps 2 lw 2 lc rgb '#4575b4' title 'neutral'

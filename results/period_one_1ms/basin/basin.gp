set terminal pngcairo size 750,650 font 'Sans,10'
set output 'basin.png'
set title 'Basin, zero pitch offset: recovered within 12 strides (7/9 recovered)'
set xlabel 'offset of z'
set ylabel 'offset of xd'
set grid
set key outside bottom center horizontal
set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05
plot 'basin.dat' using 1:($3==0?$2:1/0) with points pt 5 lc rgb '#1a9850' title 'recovered', \
  'basin.dat' using 1:($3==1?$2:1/0) with points pt 5 lc rgb '#fc8d59' title 'not recovered', \
  'basin.dat' using 1:($3==2?$2:1/0) with points pt 5 lc rgb '#d73027' title 'failed'

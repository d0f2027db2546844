# basin_mc: written by hoptune. Run `gnuplot basin_mc.gp` in this folder to re-make basin_mc.png and basin_mc.svg.
if (!exists("hoptune_svg")) { hoptune_svg = 0 }
if (hoptune_svg) {
  set terminal svg size 750,650 font 'Sans,10' dynamic background rgb 'white'
  set output 'basin_mc.svg'
} else {
  set terminal pngcairo size 750,650 font 'Sans,10'
  set output 'basin_mc.png'
}
set encoding utf8
set termoption noenhanced
set title 'Basin, 200 random starts: outcome after up to 16 strides'
set xlabel 'offset of xd'
set ylabel 'offset of z'
set grid
set key outside below horizontal
set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05
plot 'basin_mc.dat' u 1:($3==0?$2:1/0) w p pt 7 ps 1.2 lc rgb '#1a9850' t 'returned (198)', \
  'basin_mc.dat' u 1:($3==1?$2:1/0) w p pt 7 ps 1.2 lc rgb '#fdae61' t 'wandering (2)'
set output
if (!hoptune_svg) { hoptune_svg = 1; reset; load 'basin_mc.gp' }

# speed_per_hop: written by hoptune. Run `gnuplot speed_per_hop.gp` in this folder to re-make speed_per_hop.png and speed_per_hop.svg.
if (!exists("hoptune_svg")) { hoptune_svg = 0 }
if (hoptune_svg) {
  set terminal svg size 800,420 font 'Sans,10' dynamic background rgb 'white'
  set output 'speed_per_hop.svg'
} else {
  set terminal pngcairo size 800,420 font 'Sans,10'
  set output 'speed_per_hop.png'
}
set encoding utf8
set termoption noenhanced
set title 'Fig. 16: passive drop, i1 = i2 = 0: forward speed per hop'
set grid
set key outside right top vertical Left reverse
set xlabel 'hop'
set ylabel 'forward speed (m/s)'
set xrange [0.5:1.5]
set xtics 1
plot 'speed_per_hop.dat' u 1:3 w lp pt 7 ps 0.8 lw 1.5 lc rgb '#1f77b4' t 'hop travel / hop period'
set output
if (!hoptune_svg) { hoptune_svg = 1; reset; load 'speed_per_hop.gp' }

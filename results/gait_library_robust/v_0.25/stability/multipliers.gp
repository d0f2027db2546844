# multipliers: written by hoptune. Run `gnuplot multipliers.gp` in this folder to re-make multipliers.png and multipliers.svg.
if (!exists("hoptune_svg")) { hoptune_svg = 0 }
if (hoptune_svg) {
  set terminal svg size 1100,560 font 'Sans,10' dynamic background rgb 'white'
  set output 'multipliers.svg'
} else {
  set terminal pngcairo size 1100,560 font 'Sans,10'
  set output 'multipliers.png'
}
set encoding utf8
set termoption noenhanced
set multiplot layout 1,2 title 'Floquet multipliers, x_d = 0.25 m/s (spectral radius excl. neutral 0.425228966, stable)'
set grid
set key outside below horizontal
set size square
set parametric
set trange [0:2*pi]
set xrange [-1.2:1.2]
set yrange [-1.2:1.2]
set xlabel 'Re λ'
set ylabel 'Im λ'
plot cos(t), sin(t) w l lc rgb 'gray40' t 'unit circle |λ| = 1', 'multipliers.dat' u ($4==0?$1:1/0):2 w p pt 7 ps 1.3 lc rgb '#1a9850' t 'stable', 'multipliers.dat' u ($4==1?$1:1/0):2 w p pt 7 ps 1.3 lc rgb '#d73027' t 'unstable', 'multipliers.dat' u ($4==2?$1:1/0):2 w p pt 7 ps 1.3 lc rgb '#fc8d59' t 'marginal', 'multipliers.dat' u ($4==3?$1:1/0):2 w p pt 6 ps 1.8 lw 2 lc rgb '#4575b4' t 'neutral'
unset parametric
unset label 1
set size nosquare
set autoscale
set xlabel 'rank (largest first)'
set ylabel '|λ|'
set xrange [0.5:4.5]
set yrange [0:1.2]
set xtics 1
unset key
set label 2 '|λ| = 1' at graph 0.98, first 1 right offset 0,0.7 front
plot 1 w l lw 1.5 dt 2 lc rgb 'black' notitle, 'multipliers.dat' u 5:($4==0 && $3>0?$3:1/0) w p pt 7 ps 1.3 lc rgb '#1a9850' notitle, 'multipliers.dat' u 5:($4==1 && $3>0?$3:1/0) w p pt 7 ps 1.3 lc rgb '#d73027' notitle, 'multipliers.dat' u 5:($4==2 && $3>0?$3:1/0) w p pt 7 ps 1.3 lc rgb '#fc8d59' notitle, 'multipliers.dat' u 5:($4==3 && $3>0?$3:1/0) w p pt 6 ps 1.8 lw 2 lc rgb '#4575b4' notitle
unset multiplot
set output
if (!hoptune_svg) { hoptune_svg = 1; reset; load 'multipliers.gp' }

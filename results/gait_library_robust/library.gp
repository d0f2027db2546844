# library: written by hoptune. Run `gnuplot library.gp` in this folder to re-make library.png and library.svg.
if (!exists("hoptune_svg")) { hoptune_svg = 0 }
if (hoptune_svg) {
  set terminal svg size 900,800 font 'Sans,10' dynamic background rgb 'white'
  set output 'library.svg'
} else {
  set terminal pngcairo size 900,800 font 'Sans,10'
  set output 'library.png'
}
set encoding utf8
set termoption noenhanced
set multiplot layout 2,1
set grid
set key outside right top vertical Left reverse
set lmargin 10; set rmargin 46
set xlabel 'desired speed ẋ_d (m/s)'
set ylabel 'achieved mean speed (m/s)'
set xrange [-0.1:*]
plot x w l dt 2 lc rgb '#7f7f7f' t 'achieved = desired', 'library.dat' u 1:($4==0?$2:1/0):3 w yerrorbars pt 7 lc rgb '#1f77b4' t 'mean speed, bar = per-hop RMS error', 'library.dat' u 1:($4==1?$2:1/0) w p pt 2 ps 2 lc rgb '#d62728' t 'fell within 20 s'
set ylabel 'spectral radius ρ (1)'
set yrange [0:1.2]
plot 'library.dat' u 1:5 w lp pt 5 lc rgb '#2ca02c' t 'spectral radius', 'library.dat' u 1:5:6:7 w yerrorbars pt 5 lc rgb '#2ca02c' t 'its interval', 1 w l lw 1.5 dt 2 lc rgb 'black' t 'ρ = 1 (stability boundary)'
unset multiplot
set output
if (!hoptune_svg) { hoptune_svg = 1; reset; load 'library.gp' }

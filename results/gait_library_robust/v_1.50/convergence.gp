# convergence: written by hoptune. Run `gnuplot convergence.gp` in this folder to re-make convergence.png and convergence.svg.
if (!exists("hoptune_svg")) { hoptune_svg = 0 }
if (hoptune_svg) {
  set terminal svg size 900,480 font 'Sans,10' dynamic background rgb 'white'
  set output 'convergence.svg'
} else {
  set terminal pngcairo size 900,480 font 'Sans,10'
  set output 'convergence.png'
}
set encoding utf8
set termoption noenhanced
set title 'gait_library_robust v=1.50: cmaes'
set grid
set logscale y
set xlabel 'evaluation'
set ylabel 'cost, penalized (1)'
set key outside right top vertical Left reverse
plot 'convergence.dat' u 1:($4==0?$2:1/0) w p pt 7 ps 0.6 lc rgb '#7f7f7f' t 'candidate', '' u 1:($4==1?$2:1/0) w p pt 2 ps 0.8 lc rgb '#d62728' t 'failed (fell)', '' u 1:3 w steps lw 2 lc rgb '#1f77b4' t 'best so far'
set output
if (!hoptune_svg) { hoptune_svg = 1; reset; load 'convergence.gp' }

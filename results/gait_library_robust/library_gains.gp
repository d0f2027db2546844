# library_gains: written by hoptune. Run `gnuplot library_gains.gp` in this folder to re-make library_gains.png and library_gains.svg.
if (!exists("hoptune_svg")) { hoptune_svg = 0 }
if (hoptune_svg) {
  set terminal svg size 1200,1020 font 'Sans,10' dynamic background rgb 'white'
  set output 'library_gains.svg'
} else {
  set terminal pngcairo size 1200,1020 font 'Sans,10'
  set output 'library_gains.png'
}
set encoding utf8
set termoption noenhanced
set multiplot layout 3,2 title 'Gait library gait_library_robust: tuned parameters against speed'
set grid
set key outside below horizontal
set xlabel 'desired speed ẋ_d (m/s)'
set offsets graph 0.03, graph 0.03, graph 0.05, graph 0.05
set ylabel 'k_p (A/rad)'
set logscale y
plot 'library_gains.dat' u 1:2 w lp pt 7 lw 2 lc rgb '#1f77b4' t 'k_p', 0.002 w l dt 2 lc rgb '#7f7f7f' t 'search bounds', 0.04 w l dt 2 lc rgb '#7f7f7f' notitle
set ylabel 'phi_d (rad)'
unset logscale y
plot 'library_gains.dat' u 1:3 w lp pt 7 lw 2 lc rgb '#1f77b4' t 'phi_d', -0.35 w l dt 2 lc rgb '#7f7f7f' t 'search bounds', 0.05 w l dt 2 lc rgb '#7f7f7f' notitle
set ylabel 'i_c (A)'
unset logscale y
plot 'library_gains.dat' u 1:4 w lp pt 7 lw 2 lc rgb '#1f77b4' t 'i_c', 0.0003 w l dt 2 lc rgb '#7f7f7f' t 'search bounds', 0.002 w l dt 2 lc rgb '#7f7f7f' notitle
set ylabel 'k_f (rad/(m/s))'
unset logscale y
plot 'library_gains.dat' u 1:5 w lp pt 7 lw 2 lc rgb '#1f77b4' t 'k_f', 0 w l dt 2 lc rgb '#7f7f7f' t 'search bounds', 0.2 w l dt 2 lc rgb '#7f7f7f' notitle
set ylabel 'theta_b (rad)'
unset logscale y
plot 'library_gains.dat' u 1:6 w lp pt 7 lw 2 lc rgb '#1f77b4' t 'theta_b', 0 w l dt 2 lc rgb '#7f7f7f' t 'search bounds', 0.4 w l dt 2 lc rgb '#7f7f7f' notitle
set ylabel 'k_neutral (1)'
unset logscale y
plot 'library_gains.dat' u 1:7 w lp pt 7 lw 2 lc rgb '#1f77b4' t 'k_neutral', 0.2 w l dt 2 lc rgb '#7f7f7f' t 'search bounds', 1.2 w l dt 2 lc rgb '#7f7f7f' notitle
unset multiplot
set output
if (!hoptune_svg) { hoptune_svg = 1; reset; load 'library_gains.gp' }

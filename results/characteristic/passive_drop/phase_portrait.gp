# phase_portrait: written by hoptune. Run `gnuplot phase_portrait.gp` in this folder to re-make phase_portrait.png and phase_portrait.svg.
if (!exists("hoptune_svg")) { hoptune_svg = 0 }
if (hoptune_svg) {
  set terminal svg size 760,560 font 'Sans,10' dynamic background rgb 'white'
  set output 'phase_portrait.svg'
} else {
  set terminal pngcairo size 760,560 font 'Sans,10'
  set output 'phase_portrait.png'
}
set datafile separator ','
set encoding utf8
set termoption noenhanced
f = 'timeseries.csv'
set title 'Fig. 16: passive drop, i1 = i2 = 0: body pitch phase portrait'
set grid
set key outside right top vertical Left reverse
set xlabel 'body pitch φ (deg)'
set ylabel 'pitch rate φ̇ (deg/s)'
d(c) = column(c)*180/pi
plot f u (d('phi')):(column('foot_switch') > 0.5 ? 1/0 : d('phid')) w l lw 1.2 lc rgb '#1f77b4' t 'flight', f u (d('phi')):(column('foot_switch') > 0.5 ? d('phid') : 1/0) w l lw 1.2 lc rgb '#d62728' t 'stance', 'phase_portrait.dat' every ::0::0 u 1:2 w p pt 7 ps 1.5 lc rgb 'black' t 'start', 'phase_portrait.dat' every ::1::1 u 1:2 w p pt 6 ps 1.5 lw 2 lc rgb 'black' t 'end'
set output
if (!hoptune_svg) { hoptune_svg = 1; reset; load 'phase_portrait.gp' }

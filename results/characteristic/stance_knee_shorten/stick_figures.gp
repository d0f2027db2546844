# stick_figures: written by hoptune. Run `gnuplot stick_figures.gp` in this folder to re-make stick_figures.png and stick_figures.svg.
if (!exists("hoptune_svg")) { hoptune_svg = 0 }
if (hoptune_svg) {
  set terminal svg size 3007,560 font 'Sans,10' dynamic background rgb 'white'
  set output 'stick_figures.svg'
} else {
  set terminal pngcairo size 3007,560 font 'Sans,10'
  set output 'stick_figures.png'
}
set encoding utf8
set termoption noenhanced
set size ratio -1
set xrange [-0.3538893382:0.8]
set yrange [-0.06:0.62]
set xlabel 'x (m)'
set ylabel 'z (m)'
set grid
set object 1 rect from graph 0, first -0.06 to graph 1, first 0 behind fillcolor rgb '#d9d9d9' fillstyle solid 1.0 noborder
set multiplot layout 1,6 title 'Fig. 17 (h): shortening the knee (i2 < 0), hip held (one world frame in every panel)'
set lmargin 7; set rmargin 1; set tmargin 2; set bmargin 9
set key at screen 0.5, screen 0.02 center bottom horizontal Left reverse maxrows 2
set title 't = 0.00 s'
plot 0 w l lw 1.5 lc rgb 'black' t 'ground z = 0', 'stick_figures.dat' index 0 every :::0::0 u 1:2:3 w l lw 4 lc rgb variable t 'body', 'stick_figures.dat' index 1 every :::0::0 u 1:2:3 w lp lw 3 pt 7 ps 0.6 lc rgb variable t 'leg (dots: hip, knee, ankle, toe, heel)', 'stick_figures.dat' index 2 every :::0::0 u 1:2 w l lw 1.5 dt 2 lc rgb '#d62728' t 'leg spring', 'stick_figures.dat' index 3 every :::0::0 u 1:2:3:4 w vectors head filled size 0.02,20 lw 2 lc rgb '#2ca02c' t 'ground reaction force (1 mm per 4 N)'
set title 't = 0.05 s'
unset key
unset ylabel
plot 0 w l lw 1.5 lc rgb 'black' t 'ground z = 0', 'stick_figures.dat' index 0 every :::1::1 u 1:2:3 w l lw 4 lc rgb variable t 'body', 'stick_figures.dat' index 1 every :::1::1 u 1:2:3 w lp lw 3 pt 7 ps 0.6 lc rgb variable t 'leg (dots: hip, knee, ankle, toe, heel)', 'stick_figures.dat' index 2 every :::1::1 u 1:2 w l lw 1.5 dt 2 lc rgb '#d62728' t 'leg spring', 'stick_figures.dat' index 3 every :::1::1 u 1:2:3:4 w vectors head filled size 0.02,20 lw 2 lc rgb '#2ca02c' t 'ground reaction force (1 mm per 4 N)'
set title 't = 0.10 s'
plot 0 w l lw 1.5 lc rgb 'black' t 'ground z = 0', 'stick_figures.dat' index 0 every :::2::2 u 1:2:3 w l lw 4 lc rgb variable t 'body', 'stick_figures.dat' index 1 every :::2::2 u 1:2:3 w lp lw 3 pt 7 ps 0.6 lc rgb variable t 'leg (dots: hip, knee, ankle, toe, heel)', 'stick_figures.dat' index 2 every :::2::2 u 1:2 w l lw 1.5 dt 2 lc rgb '#d62728' t 'leg spring', 'stick_figures.dat' index 3 every :::2::2 u 1:2:3:4 w vectors head filled size 0.02,20 lw 2 lc rgb '#2ca02c' t 'ground reaction force (1 mm per 4 N)'
set title 't = 0.15 s'
plot 0 w l lw 1.5 lc rgb 'black' t 'ground z = 0', 'stick_figures.dat' index 0 every :::3::3 u 1:2:3 w l lw 4 lc rgb variable t 'body', 'stick_figures.dat' index 1 every :::3::3 u 1:2:3 w lp lw 3 pt 7 ps 0.6 lc rgb variable t 'leg (dots: hip, knee, ankle, toe, heel)', 'stick_figures.dat' index 2 every :::3::3 u 1:2 w l lw 1.5 dt 2 lc rgb '#d62728' t 'leg spring', 'stick_figures.dat' index 3 every :::3::3 u 1:2:3:4 w vectors head filled size 0.02,20 lw 2 lc rgb '#2ca02c' t 'ground reaction force (1 mm per 4 N)'
set title 't = 0.20 s'
plot 0 w l lw 1.5 lc rgb 'black' t 'ground z = 0', 'stick_figures.dat' index 0 every :::4::4 u 1:2:3 w l lw 4 lc rgb variable t 'body', 'stick_figures.dat' index 1 every :::4::4 u 1:2:3 w lp lw 3 pt 7 ps 0.6 lc rgb variable t 'leg (dots: hip, knee, ankle, toe, heel)', 'stick_figures.dat' index 2 every :::4::4 u 1:2 w l lw 1.5 dt 2 lc rgb '#d62728' t 'leg spring', 'stick_figures.dat' index 3 every :::4::4 u 1:2:3:4 w vectors head filled size 0.02,20 lw 2 lc rgb '#2ca02c' t 'ground reaction force (1 mm per 4 N)'
set title 't = 0.25 s'
plot 0 w l lw 1.5 lc rgb 'black' t 'ground z = 0', 'stick_figures.dat' index 0 every :::5::5 u 1:2:3 w l lw 4 lc rgb variable t 'body', 'stick_figures.dat' index 1 every :::5::5 u 1:2:3 w lp lw 3 pt 7 ps 0.6 lc rgb variable t 'leg (dots: hip, knee, ankle, toe, heel)', 'stick_figures.dat' index 2 every :::5::5 u 1:2 w l lw 1.5 dt 2 lc rgb '#d62728' t 'leg spring', 'stick_figures.dat' index 3 every :::5::5 u 1:2:3:4 w vectors head filled size 0.02,20 lw 2 lc rgb '#2ca02c' t 'ground reaction force (1 mm per 4 N)'
unset multiplot
set output
if (!hoptune_svg) { hoptune_svg = 1; reset; load 'stick_figures.gp' }

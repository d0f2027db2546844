# states: written by hoptune. Run `gnuplot states.gp` in this folder to re-make states.png and states.svg.
if (!exists("hoptune_svg")) { hoptune_svg = 0 }
if (hoptune_svg) {
  set terminal svg size 1000,1700 font 'Sans,9' dynamic background rgb 'white'
  set output 'states.svg'
} else {
  set terminal pngcairo size 1000,1700 font 'Sans,9'
  set output 'states.png'
}
set datafile separator ','
set encoding utf8
set termoption noenhanced
f = 'timeseries.csv'
set multiplot layout 9,1 title 'Fig. 17 (f): extending the knee (i2 > 0), hip held'
set lmargin 12; set rmargin 30; set tmargin 0.8; set bmargin 3
set grid
set key outside right top vertical Left reverse width -2
set xlabel 'time t (s)' offset 0,0.5
set xrange [0:0.25]
set object 1 rect from 0, graph 0 to 0.25, graph 1 behind fillcolor rgb '#e6e6e6' fillstyle solid 1.0 noborder
set ylabel 'x (m)'
plot f u 't':'x' w l lw 1.5 t 'hip x', keyentry w boxes fillcolor rgb '#e6e6e6' fillstyle solid 1.0 noborder t 'stance (foot switch on)'
set ylabel 'ẋ (m/s)'
plot f u 't':'xd' w l lw 1.5 t 'hip ẋ'
set ylabel 'z (m)'
plot f u 't':'z' w l lw 1.5 t 'hip z'
set ylabel 'ż (m/s)'
plot f u 't':'zd' w l lw 1.5 t 'hip ż'
set ylabel 'φ (deg)'
plot f u 't':(column('phi')*180/pi) w l lw 1.5 t 'body pitch φ'
set ylabel 'r (m)'
plot f u 't':'r' w l lw 1.5 t 'leg length r', f u 't':'r_ideal' w l dt 2 t 'r if q3 = q2'
set ylabel 'θ (deg)'
plot f u 't':(column('theta')*180/pi) w l lw 1.5 t 'leg angle θ', f u 't':(column('theta_ideal')*180/pi) w l dt 2 t 'θ if q3 = q2'
set ylabel 'foot switch'
set yrange [-0.2:1.2]
set ytics ('off' 0, 'on' 1)
plot f u 't':'foot_switch' w steps lw 1.5 t 'foot switch'
set autoscale y
set ytics autofreq
set ylabel 'i (mA)'
plot f u 't':(column('i1')*1000) w steps lw 1.5 t 'hip valve i1', f u 't':(column('i2')*1000) w steps lw 1.5 t 'knee valve i2'
unset multiplot
set output
if (!hoptune_svg) { hoptune_svg = 1; reset; load 'states.gp' }

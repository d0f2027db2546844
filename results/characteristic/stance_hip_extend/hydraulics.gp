# hydraulics: written by hoptune. Run `gnuplot hydraulics.gp` in this folder to re-make hydraulics.png and hydraulics.svg.
if (!exists("hoptune_svg")) { hoptune_svg = 0 }
if (hoptune_svg) {
  set terminal svg size 1000,1000 font 'Sans,9' dynamic background rgb 'white'
  set output 'hydraulics.svg'
} else {
  set terminal pngcairo size 1000,1000 font 'Sans,9'
  set output 'hydraulics.png'
}
set datafile separator ','
set encoding utf8
set termoption noenhanced
f = 'timeseries.csv'
set multiplot layout 4,1 title 'Fig. 17 (e): extending the hip (i1 > 0), knee held: actuators'
set lmargin 12; set rmargin 30; set tmargin 0.8; set bmargin 3
set grid
set key outside right top vertical Left reverse width -2
set xlabel 'time t (s)' offset 0,0.5
set xrange [0:0.25]
set object 1 rect from 0, graph 0 to 0.054, graph 1 behind fillcolor rgb '#e6e6e6' fillstyle solid 1.0 noborder
set object 2 rect from 0.06, graph 0 to 0.215, graph 1 behind fillcolor rgb '#e6e6e6' fillstyle solid 1.0 noborder
set ylabel 'pressure (MPa)'
plot f u 't':(column('hip_P1')/1e6) w l t 'hip P1', f u 't':(column('hip_P2')/1e6) w l t 'hip P2', f u 't':(column('knee_P1')/1e6) w l t 'knee P1', f u 't':(column('knee_P2')/1e6) w l t 'knee P2', keyentry w boxes fillcolor rgb '#e6e6e6' fillstyle solid 1.0 noborder t 'stance (foot switch on)'
set ylabel 'force (N)'
plot f u 't':'hip_force' w l t 'hip actuator', f u 't':'knee_force' w l t 'knee actuator'
set ylabel 'ground force (N)'
plot f u 't':'grf_z' w l t 'vertical', f u 't':'grf_x' w l t 'horizontal'
set ylabel 'energy (J)'
plot f u 't':(column('hip_supply_energy')+column('knee_supply_energy')) w l t 'supply energy', f u 't':'mechanical_energy' w l t 'mechanical energy'
unset multiplot
set output
if (!hoptune_svg) { hoptune_svg = 1; reset; load 'hydraulics.gp' }

# actuator: written by hoptune. Run `gnuplot actuator.gp` in this folder to re-make actuator.png and actuator.svg.
if (!exists("hoptune_svg")) { hoptune_svg = 0 }
if (hoptune_svg) {
  set terminal svg size 1000,1000 font 'Sans,9' dynamic background rgb 'white'
  set output 'actuator.svg'
} else {
  set terminal pngcairo size 1000,1000 font 'Sans,9'
  set output 'actuator.png'
}
set datafile separator ','
set encoding utf8
set termoption noenhanced
set grid
set key outside right top vertical Left reverse
set multiplot layout 4,1 title 'Servo-actuator bench (step)'
set lmargin 12; set rmargin 28
set xlabel 'time t (s)' offset 0,0.5
f = 'actuator.csv'
set ylabel 'x1 (mm)'
plot f u 't':(column('x')*1000) w l lw 1.5 t 'piston x1', f u 't':(column('x_ref')*1000) w l dt 2 t 'reference'
set ylabel 'ẋ1 (m/s)'
plot f u 't':'xdot' w l lw 1.5 t 'piston speed'
set ylabel 'f1 (N)'
plot f u 't':'force' w l lw 1.5 t 'piston force'
set ylabel 'i1 (mA)'
plot f u 't':(column('current')*1000) w steps lw 1.5 t 'valve current'
unset multiplot
set output
if (!hoptune_svg) { hoptune_svg = 1; reset; load 'actuator.gp' }

# Draws the paper's figures from a samples.csv (columns of sim/README.md) as PNG files.
# Usage: gnuplot -e "dir='RUN_DIR'; title='NAME'" tools/plot/plot_samples.gp
# With changes='FILE.gp' (wmr-plot writes DIR/parameter_changes.gp from a recording's applied live
# parameter changes, issue 15), every time-axis figure gets a dashed line and a label at each.
# Column numbers: 1 t, 2 x, 3 y, 4 phi, 5 xw, 6 yw, 7 l, 8 v, 9 w, 10 w_rw, 11 w_lw, 12 e1, 13 e2,
# 14 e3, 15 s1, 16 s2, 17 tau_r, 18 tau_l, 19 ldot, 20 v_weld.
if (!exists("dir")) dir = "."
if (!exists("title")) title = dir
csv = dir . "/samples.csv"
set datafile separator ","
set terminal pngcairo size 1000,600 enhanced font "DejaVu Sans,11"
set grid
set key top right
deg = 180.0 / pi
if (exists("changes")) load changes

do for [span in "5 20 0"] {
  suffix = (span eq "0") ? "full" : span . "s"
  set output dir . "/errors_" . suffix . ".png"
  set title title . ": tracking errors (" . ((span eq "0") ? "full run" : "first " . span . " s") . ")"
  set xlabel "time [s]"
  set ylabel "e1, e2 [mm]"
  set y2label "e3 [deg]"
  set y2tics
  set ytics nomirror
  if (span eq "0") { set autoscale x } else { set xrange [0:span+0] }
  plot csv every ::1 using 1:($12*1000) with lines lw 2 title "e1 [mm]", \
       "" every ::1 using 1:($13*1000) with lines lw 2 title "e2 [mm]", \
       "" every ::1 using 1:($14*deg) axes x1y2 with lines lw 2 title "e3 [deg]"
  unset y2tics
  unset y2label
  set ytics mirror
}
set xrange [0:5]
set output dir . "/sliding_surfaces_5s.png"
set title title . ": sliding surfaces (first 5 s)"
set ylabel "s1 [m/s], s2 [rad/s]"
plot csv every ::1 using 1:15 with lines lw 2 title "s1 [m/s]", \
     "" every ::1 using 1:16 with lines lw 2 title "s2 [rad/s]"

set output dir . "/wheel_speeds_5s.png"
set title title . ": wheel angular velocities (first 5 s)"
set ylabel "wheel speed [rad/s]"
plot csv every ::1 using 1:10 with lines lw 2 title "right wheel", \
     "" every ::1 using 1:11 with lines lw 2 title "left wheel"

set autoscale x
set output dir . "/wheel_speeds_full.png"
set title title . ": wheel angular velocities (full run)"
replot

set output dir . "/velocities.png"
set title title . ": linear velocity of the robot and of the welding point"
set ylabel "speed [mm/s]"
plot csv every ::1 using 1:($8*1000) with lines lw 1 title "robot centre v", \
     "" every ::1 using 1:($20*1000) with lines lw 2 title "welding point", \
     7.5 with lines dt 2 lc rgb "black" title "7.5 mm/s"

set output dir . "/velocities_5s.png"
set xrange [0:5]
set title title . ": linear velocities (first 5 s)"
replot
set autoscale x

set output dir . "/torch_length.png"
set title title . ": torch length"
set ylabel "l [mm]"
plot csv every ::1 using 1:($7*1000) with lines lw 2 title "torch length l"

unset arrow
unset label
set output dir . "/path.png"
set title title . ": path in the plane"
set xlabel "x [m]"
set ylabel "y [m]"
set size ratio -1
set key bottom right
# Reference point from (18) inverted: R = W + Rot(phi) [e1, e2].
plot csv every ::1 using ($5 + cos($4)*$12 - sin($4)*$13):($6 + sin($4)*$12 + cos($4)*$13) \
       with lines lw 4 lc rgb "#bbbbbb" title "reference seam", \
     "" every ::1 using 5:6 with lines lw 1.5 lc rgb "red" title "welding point", \
     "" every ::1 using 2:3 with lines lw 1.5 lc rgb "blue" title "robot centre"

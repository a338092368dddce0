# The fleet scale benchmark against N (bench/fleet_scale.py --csv F --plot P):
#   gnuplot -e "csv='F'; out='P.png'" tools/plot/plot_fleet.gp
# One line per fleet mode; real time unless the title says lockstep. Columns: CSV_FIELDS in
# bench/fleet_scale.py (mode, pacing, n, rc, robot_cycles, plant_us_rc, ctrl_us_rc, rec_us_rc,
# hil_us_rc, lat_p50_us, lat_p99_us, late_pct, safe, rec_loss, rcvbuf_errors, uncontrolled,
# robot_cycles_per_s, n_times_single_per_s, unanswered).
set terminal pngcairo size 1500,900 font ",10" noenhanced
set output out
set datafile separator ","
set key top left
set logscale x 2
set xlabel "robots N"
set grid
sel(m, p, c) = (strcol(1) eq m && strcol(2) eq p) ? column(c) : 1/0
pp = "process-per-robot"
in = "instances"
set multiplot layout 2,3 title "wmr-hil fleet: cost against the number of robots (bench/fleet_scale.py)"

set title "CPU per robot-cycle, real time, recorder on"
set ylabel "us"
plot csv using 3:(sel(pp, "realtime", 6)) every ::1 with linespoints title "plant, ".pp, \
     csv using 3:(sel(pp, "realtime", 7)) every ::1 with linespoints title "controller, ".pp, \
     csv using 3:(sel(in, "realtime", 6)) every ::1 with linespoints title "plant, ".in, \
     csv using 3:(sel(in, "realtime", 7)) every ::1 with linespoints title "controller, ".in, \
     csv using 3:(sel(in, "realtime", 8)) every ::1 with linespoints title "recorder, ".in

set title "loop latency (sensor written -> command received), worst robot"
set ylabel "us"
set logscale y
plot csv using 3:(sel(pp, "realtime", 10)) every ::1 with linespoints title "p50, ".pp, \
     csv using 3:(sel(pp, "realtime", 11)) every ::1 with linespoints title "p99, ".pp, \
     csv using 3:(sel(in, "realtime", 10)) every ::1 with linespoints title "p50, ".in, \
     csv using 3:(sel(in, "realtime", 11)) every ::1 with linespoints title "p99, ".in
unset logscale y

set title "late commands"
set ylabel "% of robot-cycles"
plot csv using 3:(sel(pp, "realtime", 12)) every ::1 with linespoints title pp, \
     csv using 3:(sel(in, "realtime", 12)) every ::1 with linespoints title in, \
     1 with lines dashtype 2 title "goal: < 1 %"

set title "safe-state entries"
set ylabel "entries"
plot csv using 3:(sel(pp, "realtime", 13)) every ::1 with linespoints title pp, \
     csv using 3:(sel(in, "realtime", 13)) every ::1 with linespoints title in

set title "recorder loss (cyclic topics), unanswered sensor samples, kernel UDP receive-buffer drops"
set ylabel "samples"
plot csv using 3:(sel(pp, "realtime", 14)) every ::1 with linespoints title "recorder, ".pp, \
     csv using 3:(sel(in, "realtime", 14)) every ::1 with linespoints title "recorder, ".in, \
     csv using 3:(sel(pp, "realtime", 19)) every ::1 with linespoints title "unanswered, ".pp, \
     csv using 3:(sel(in, "realtime", 19)) every ::1 with linespoints title "unanswered, ".in, \
     csv using 3:(sel(pp, "realtime", 15)) every ::1 with linespoints title "RcvbufErrors, ".pp, \
     csv using 3:(sel(in, "realtime", 15)) every ::1 with linespoints title "RcvbufErrors, ".in

set title "lockstep: aggregate robot-cycles per second"
set ylabel "robot-cycles/s"
set logscale y
plot csv using 3:(sel(pp, "lockstep", 17)) every ::1 with linespoints title pp, \
     csv using 3:(sel(in, "lockstep", 17)) every ::1 with linespoints title in, \
     csv using 3:(sel(in, "lockstep", 18)) every ::1 with lines dashtype 2 title "N x N=1, ".in
unset multiplot

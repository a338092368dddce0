# Heat maps of a two-parameter sweep grid (wmr-sweep writes DIR/heatmap.dat and calls this).
# Usage: gnuplot -e "dir='DIR'; title='NAME'; xl='X LABEL'; yl='Y LABEL'; xt='\"0.25\" 0, ...';
#        yt='...'" tools/plot/plot_sweep.gp
# heatmap.dat columns: 1 ix, 2 iy, 3 x, 4 y, 5 convergence_time_s, 6 max_e2_mm (after
# convergence), 7 welding_speed_rms_error_mm_s (after convergence); NaN: never converged (the
# cell is left white).
if (!exists("dir")) dir = "."
if (!exists("title")) title = dir
dat = dir . "/heatmap.dat"
set terminal pngcairo size 820,680 enhanced font "DejaVu Sans,11"
set xlabel xl noenhanced
set ylabel yl noenhanced
eval("set xtics (" . xt . ") rotate by 45 right")
eval("set ytics (" . yt . ")")
set tics nomirror
set palette defined (0 "#1a9850", 0.5 "#fee08b", 1 "#d73027")
set size ratio -1
set offsets 0.5, 0.5, 0.5, 0.5
array col[3] = [5, 6, 7]
array file[3] = ["heatmap_convergence_time.png", "heatmap_max_e2_after_convergence.png", \
                 "heatmap_welding_speed_error.png"]
array what[3] = ["convergence time [s]", "max |e2| after convergence [mm]", \
                 "welding-speed RMS error after convergence [mm/s]"]
do for [k=1:3] {
  set output dir . "/" . file[k]
  set title title . ": " . what[k] . "\n(white: never converged)" noenhanced
  set cblabel what[k]
  set logscale cb
  plot dat using 1:2:(column(col[k])) with image notitle
}

# gnuplot script written by mixtool; data in dem_rep_sp5.dat
# Render another format with: gnuplot -e "outfile='name.png'" this.gp
if (!exists("outfile")) outfile = 'dem_rep_sp5.svg'
ext = outfile[strlen(outfile)-2:strlen(outfile)]
if (ext eq "png") {
  set terminal pngcairo size 800,560 enhanced font "Sans,11"
} else { if (ext eq "pdf") {
  set terminal pdfcairo size 8in,5.6in enhanced font "Sans,9"
} else {
  set terminal svg size 800,560 enhanced font "Sans,12" background "white"
} }
set output outfile
set encoding utf8
set title 'Rep. SP5 (UMDSP5): DEM-predicted and measured gyratory compaction'
set xlabel 'Gyrations, N'
set ylabel '%Gmm'
set grid lc rgb "#dddddd"
set key bottom right box opaque width 2
plot 'dem_rep_sp5.dat' index 0 using 1:3:4 with filledcurves fs transparent solid 0.2 noborder lc rgb '#d62728' title 'DEM mean +/- 1 SD of the 3 specimens', \
     'dem_rep_sp5.dat' index 1 using 1:2 with linespoints lw 1.5 pt 7 lc rgb '#d62728' title 'DEM, mean of 3 specimens (200 particles, D = 35 mm)', \
     'dem_rep_sp5.dat' index 2 using 1:2 with points pt 7 ps 1.1 lc rgb '#1f77b4' title 'Table 5.10 (mean of 2 specimens)', \
     'dem_rep_sp5.dat' index 3 using 1:2 with points pt 7 ps 1.1 lc rgb '#2ca02c' title 'the same, corrected to the measured Gmb (AASHTO T 312)'

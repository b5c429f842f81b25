# gnuplot script written by mixtool; data in mastercurve_shift_factors.dat
# Render another format with: gnuplot -e "outfile='name.png'" this.gp
if (!exists("outfile")) outfile = 'mastercurve_shift_factors.svg'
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
set title 'Shift factors (second-order polynomial, Tref = 6 °C)'
set xlabel 'Temperature, °C'
set ylabel 'log10 a\_T'
set grid lc rgb "#dddddd"
set key top right box opaque width 2
plot 'mastercurve_shift_factors.dat' index 0 using 1:2 with points pt 7 ps 1.1 lc rgb '#1f77b4' title 'B34', \
     'mastercurve_shift_factors.dat' index 1 using 1:2 with lines lw 1.5 lc rgb '#1f77b4' notitle, \
     'mastercurve_shift_factors.dat' index 2 using 1:2 with points pt 7 ps 1.1 lc rgb '#ff7f0e' title 'A44', \
     'mastercurve_shift_factors.dat' index 3 using 1:2 with lines lw 1.5 lc rgb '#ff7f0e' notitle, \
     'mastercurve_shift_factors.dat' index 4 using 1:2 with points pt 7 ps 1.1 lc rgb '#2ca02c' title 'B44', \
     'mastercurve_shift_factors.dat' index 5 using 1:2 with lines lw 1.5 lc rgb '#2ca02c' notitle, \
     'mastercurve_shift_factors.dat' index 6 using 1:2 with points pt 7 ps 1.1 lc rgb '#d62728' title 'C44', \
     'mastercurve_shift_factors.dat' index 7 using 1:2 with lines lw 1.5 lc rgb '#d62728' notitle, \
     'mastercurve_shift_factors.dat' index 8 using 1:2 with points pt 7 ps 1.1 lc rgb '#9467bd' title 'D44', \
     'mastercurve_shift_factors.dat' index 9 using 1:2 with lines lw 1.5 lc rgb '#9467bd' notitle, \
     'mastercurve_shift_factors.dat' index 10 using 1:2 with points pt 7 ps 1.1 lc rgb '#8c564b' title 'D43', \
     'mastercurve_shift_factors.dat' index 11 using 1:2 with lines lw 1.5 lc rgb '#8c564b' notitle, \
     'mastercurve_shift_factors.dat' index 12 using 1:2 with points pt 7 ps 1.1 lc rgb '#e377c2' title 'RG3', \
     'mastercurve_shift_factors.dat' index 13 using 1:2 with lines lw 1.5 lc rgb '#e377c2' notitle, \
     'mastercurve_shift_factors.dat' index 14 using 1:2 with points pt 7 ps 1.1 lc rgb '#7f7f7f' title 'MnSP5', \
     'mastercurve_shift_factors.dat' index 15 using 1:2 with lines lw 1.5 lc rgb '#7f7f7f' notitle, \
     'mastercurve_shift_factors.dat' index 16 using 1:2 with points pt 7 ps 1.1 lc rgb '#bcbd22' title 'UMDSP5', \
     'mastercurve_shift_factors.dat' index 17 using 1:2 with lines lw 1.5 lc rgb '#bcbd22' notitle

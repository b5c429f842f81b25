# gnuplot script written by mixtool; data in mastercurve_MnSP5.dat
# Render another format with: gnuplot -e "outfile='name.png'" this.gp
if (!exists("outfile")) outfile = 'mastercurve_MnSP5.svg'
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
set title 'MnSP5: |E*| master curve at Tref = 6 °C (Se/Sy = 0.164)'
set xlabel 'Reduced frequency, Hz'
set ylabel '|E*|, GPa'
set grid lc rgb "#dddddd"
set key bottom right box opaque width 2
set logscale x
set format x "10^{%L}"
set logscale y
plot 'mastercurve_MnSP5.dat' index 0 using 1:2 with points pt 5 ps 1.1 lc rgb '#1f77b4' title '-12 °C (shifted)', \
     'mastercurve_MnSP5.dat' index 1 using 1:2 with points pt 7 ps 1.1 lc rgb '#ff7f0e' title '6 °C (shifted)', \
     'mastercurve_MnSP5.dat' index 2 using 1:2 with points pt 9 ps 1.1 lc rgb '#2ca02c' title '24 °C (shifted)', \
     'mastercurve_MnSP5.dat' index 3 using 1:2 with lines lw 1.5 lc rgb '#222222' title 'sigmoid fit'

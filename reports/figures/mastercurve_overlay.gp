# gnuplot script written by mixtool; data in mastercurve_overlay.dat
# Render another format with: gnuplot -e "outfile='name.png'" this.gp
if (!exists("outfile")) outfile = 'mastercurve_overlay.svg'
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
set title 'Diametral |E*| master curves at Tref = 6 °C (cf. report Figure 5.11)'
set xlabel 'Reduced frequency, Hz'
set ylabel '|E*|, GPa'
set grid lc rgb "#dddddd"
set key bottom right box opaque width 2
set logscale x
set format x "10^{%L}"
set logscale y
plot 'mastercurve_overlay.dat' index 0 using 1:2 with lines lw 1.5 lc rgb '#1f77b4' title 'B34', \
     'mastercurve_overlay.dat' index 1 using 1:2 with lines lw 1.5 lc rgb '#ff7f0e' title 'A44', \
     'mastercurve_overlay.dat' index 2 using 1:2 with lines lw 1.5 lc rgb '#2ca02c' title 'B44', \
     'mastercurve_overlay.dat' index 3 using 1:2 with lines lw 1.5 lc rgb '#d62728' title 'C44', \
     'mastercurve_overlay.dat' index 4 using 1:2 with lines lw 1.5 lc rgb '#9467bd' title 'D44', \
     'mastercurve_overlay.dat' index 5 using 1:2 with lines lw 1.5 dt 2 lc rgb '#8c564b' title 'D43', \
     'mastercurve_overlay.dat' index 6 using 1:2 with lines lw 1.5 dt 2 lc rgb '#e377c2' title 'RG3', \
     'mastercurve_overlay.dat' index 7 using 1:2 with lines lw 1.5 dt 2 lc rgb '#7f7f7f' title 'MnSP5', \
     'mastercurve_overlay.dat' index 8 using 1:2 with lines lw 1.5 dt 2 lc rgb '#bcbd22' title 'UMDSP5'

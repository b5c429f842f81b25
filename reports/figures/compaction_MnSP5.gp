# gnuplot script written by mixtool; data in compaction_MnSP5.dat
# Render another format with: gnuplot -e "outfile='name.png'" this.gp
if (!exists("outfile")) outfile = 'compaction_MnSP5.svg'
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
set title 'MnSP5: gyratory compaction curves'
set xlabel 'Gyrations, N'
set ylabel '%Gmm'
set grid lc rgb "#dddddd"
set key bottom right box opaque width 2
set logscale x
set format x "%g"
set arrow from 50, graph 0 to 50, graph 1 nohead dt 3 lc rgb '#555555'
set label 'Ndesign = 50' at 50, graph 0.96 right offset -0.6,0 front
plot 'compaction_MnSP5.dat' index 0 using 1:2 with points pt 6 ps 1.1 lc rgb '#1f77b4' title 'SP5-1 (from heights)', \
     'compaction_MnSP5.dat' index 1 using 1:2 with lines lw 1.5 lc rgb '#1f77b4' title 'SP5-1 kww fit', \
     'compaction_MnSP5.dat' index 2 using 1:2 with points pt 7 ps 1.1 lc rgb '#2ca02c' title 'SP5-2 (from heights)', \
     'compaction_MnSP5.dat' index 3 using 1:2 with lines lw 1.5 lc rgb '#2ca02c' title 'SP5-2 kww fit'

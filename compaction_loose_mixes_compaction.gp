# gnuplot script written by mixtool; data in compaction_loose_mixes_compaction.dat
# Render another format with: gnuplot -e "outfile='name.png'" this.gp
if (!exists("outfile")) outfile = 'compaction_loose_mixes_compaction.svg'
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
set title 'Gyratory compaction curve'
set xlabel 'Gyrations, N'
set ylabel '%Gmm'
set grid lc rgb "#dddddd"
set key bottom right box opaque
set logscale x
set format x "10^{%L}"
set xrange [0.8:62.5]
set arrow from 50,graph 0 to 50,graph 1 nohead dt 2 lc rgb "#555555"
set label "N_{des} = 50" at 50,graph 0.96 right offset -0.5,0 font ",10"
set arrow from graph 0,first 95 to graph 1,first 95 nohead dt 3 lc rgb "#999999"
plot 'compaction_loose_mixes_compaction.dat' index 0 using 1:2 with points pt 7 ps 1.1 lc rgb '#1f77b4' title 'SP5-1', \
     'compaction_loose_mixes_compaction.dat' index 1 using 1:2 with lines lw 1.5 lc rgb '#1f77b4' title 'SP5-1 kww', \
     'compaction_loose_mixes_compaction.dat' index 2 using 1:2 with points pt 9 ps 1.1 lc rgb '#d62728' title 'SP5-2', \
     'compaction_loose_mixes_compaction.dat' index 3 using 1:2 with lines lw 1.5 lc rgb '#d62728' title 'SP5-2 kww'

# gnuplot script written by mixtool; data in compaction_eq44_table42.dat
# Render another format with: gnuplot -e "outfile='name.png'" this.gp
if (!exists("outfile")) outfile = 'compaction_eq44_table42.svg'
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
set title 'Equation 4.4 with Table 4.2'."'".'s parameters (Indiana Superpave 5, Cat 3)'
set xlabel 'Gyrations, N'
set ylabel '%Gmm'
set grid lc rgb "#dddddd"
set key bottom right box opaque width 2
set logscale x
set format x "%g"
set arrow from graph 0, first 95 to graph 1, first 95 nohead dt 3 lc rgb '#555555'
plot 'compaction_eq44_table42.dat' index 0 using 1:2 with lines lw 1.5 lc rgb '#1f77b4' title 'Cat3:N30', \
     'compaction_eq44_table42.dat' index 1 using 1:2 with lines lw 1.5 lc rgb '#d62728' title 'Cat3:N50', \
     'compaction_eq44_table42.dat' index 2 using 1:2 with lines lw 1.5 lc rgb '#2ca02c' title 'Cat3:N70', \
     'compaction_eq44_table42.dat' index 3 using 1:2 with lines lw 1.5 lc rgb '#9467bd' title 'Cat3:N100'

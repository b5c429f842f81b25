# gnuplot script written by mixtool; data in gradation_045_rep_sp5.dat
# Render another format with: gnuplot -e "outfile='name.png'" this.gp
if (!exists("outfile")) outfile = 'gradation_045_rep_sp5.svg'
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
set title '0.45-power gradation chart: Rep. SP5 against Indiana'."'".'s SP5 (9.5 mm NMAS)'
set xlabel 'Sieve size, mm (scaled to the 0.45 power)'
set ylabel 'Passing, %'
set grid lc rgb "#dddddd"
set key top left box opaque width 2
set xrange [0:3.209569102596605]
set yrange [0:100]
set xtics ('0.075' 0.3117292599534999, '0.3' 0.5817073679279383, '0.6' 0.7946356822402044, '1.18' 1.0773254099250416, '2.36' 1.4716698795820382, '4.75' 2.016100253962929, '9.5' 2.754074108566122, '12.5' 3.1160865073753445)
set xtics rotate by -60
plot 'gradation_045_rep_sp5.dat' index 0 using 1:2 with linespoints lw 1.5 pt 7 lc rgb '#1f77b4' title 'Indiana SP5 (Table 5.3/5.9)', \
     'gradation_045_rep_sp5.dat' index 1 using 1:2 with linespoints lw 1.5 pt 5 lc rgb '#d62728' title 'Rep. SP5 (Table 5.9)', \
     'gradation_045_rep_sp5.dat' index 2 using 1:2 with linespoints lw 1.5 pt 9 lc rgb '#2ca02c' title 'optimised blend', \
     'gradation_045_rep_sp5.dat' index 3 using 1:2 with lines lw 1.5 dt 2 lc rgb '#555555' title 'maximum density line (12.5 mm)', \
     'gradation_045_rep_sp5.dat' index 4 using 1:2 with points pt 8 ps 1.1 lc rgb '#000000' title 'M 323 control points', \
     'gradation_045_rep_sp5.dat' index 5 using 1:2 with points pt 8 ps 1.1 lc rgb '#000000' notitle

# gnuplot script written by mixtool; data in anova_scb_fracture_toughness__12_tukey.dat
# Render another format with: gnuplot -e "outfile='name.png'" this.gp
if (!exists("outfile")) outfile = 'anova_scb_fracture_toughness__12_tukey.svg'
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
set title 'Tukey 95% simultaneous intervals: SCB fracture toughness KIc at -12 °C'
set xlabel 'Difference of means, MPa m\^0.5'
set ylabel ''
set grid lc rgb "#dddddd"
set key outside top center horizontal box opaque width 2
set yrange [0.3:3.7]
set ytics ('MnSP5-RG3' 3, 'UMDSP5-RG3' 2, 'UMDSP5-MnSP5' 1)
set arrow from 0, graph 0 to 0, graph 1 nohead dt 2 lc rgb '#333333'
set ytics font ',8'
plot 'anova_scb_fracture_toughness__12_tukey.dat' index 0 using 1:2:3:4 with xerrorbars pt 7 lc rgb '#c0392b' title 'significant', \
     'anova_scb_fracture_toughness__12_tukey.dat' index 1 using 1:2:3:4 with xerrorbars pt 7 lc rgb '#7f8c8d' title 'not significant'

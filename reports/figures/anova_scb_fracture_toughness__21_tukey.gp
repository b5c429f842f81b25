# gnuplot script written by mixtool; data in anova_scb_fracture_toughness__21_tukey.dat
# Render another format with: gnuplot -e "outfile='name.png'" this.gp
if (!exists("outfile")) outfile = 'anova_scb_fracture_toughness__21_tukey.svg'
ext = outfile[strlen(outfile)-2:strlen(outfile)]
if (ext eq "png") {
  set terminal pngcairo size 800,768 enhanced font "Sans,11"
} else { if (ext eq "pdf") {
  set terminal pdfcairo size 8in,7.68in enhanced font "Sans,9"
} else {
  set terminal svg size 800,768 enhanced font "Sans,12" background "white"
} }
set output outfile
set encoding utf8
set title 'Tukey 95% simultaneous intervals: SCB fracture toughness KIc at -21 °C'
set xlabel 'Difference of means, MPa m\^0.5'
set ylabel ''
set grid lc rgb "#dddddd"
set key outside top center horizontal box opaque width 2
set yrange [0.3:36.7]
set ytics ('A44-B34' 36, 'B44-B34' 35, 'C44-B34' 34, 'D44-B34' 33, 'D43-B34' 32, 'RG3-B34' 31, 'MnSP5-B34' 30, 'UMDSP5-B34' 29, 'B44-A44' 28, 'C44-A44' 27, 'D44-A44' 26, 'D43-A44' 25, 'RG3-A44' 24, 'MnSP5-A44' 23, 'UMDSP5-A44' 22, 'C44-B44' 21, 'D44-B44' 20, 'D43-B44' 19, 'RG3-B44' 18, 'MnSP5-B44' 17, 'UMDSP5-B44' 16, 'D44-C44' 15, 'D43-C44' 14, 'RG3-C44' 13, 'MnSP5-C44' 12, 'UMDSP5-C44' 11, 'D43-D44' 10, 'RG3-D44' 9, 'MnSP5-D44' 8, 'UMDSP5-D44' 7, 'RG3-D43' 6, 'MnSP5-D43' 5, 'UMDSP5-D43' 4, 'MnSP5-RG3' 3, 'UMDSP5-RG3' 2, 'UMDSP5-MnSP5' 1)
set arrow from 0, graph 0 to 0, graph 1 nohead dt 2 lc rgb '#333333'
set ytics font ',8'
plot 'anova_scb_fracture_toughness__21_tukey.dat' index 0 using 1:2:3:4 with xerrorbars pt 7 lc rgb '#c0392b' title 'significant', \
     'anova_scb_fracture_toughness__21_tukey.dat' index 1 using 1:2:3:4 with xerrorbars pt 7 lc rgb '#7f8c8d' title 'not significant'
